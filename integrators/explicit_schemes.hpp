#pragma once
// Fixed-step explicit schemes. They split each advance interval into equal
// sub-steps no longer than max_substep, so the body's step size is set by
// the user independently of the fluid time step (which a stiff mooring or a
// light body may need to be much smaller).
#include "integrators/ode_integrator.hpp"

#include <Eigen/Dense>

namespace mps2d::integrators {

/// What an explicit scheme does when its sub-step is above the linear
/// stability limit of the system it is given (a stiff mooring spring whose
/// natural period is far below the fluid step).
enum class StiffnessCheck {
  Off,      ///< no check: an unstable sub-step blows up
  Fail,     ///< throw std::runtime_error naming the limit and the fixes
  Substep,  ///< cut the advance interval into more sub-steps until stable
};

/// The rule (checked once per advance call, at its start):
///  J = df/dy at (t0, y0) by forward differences at two step sizes, entries
///  that disagree (a jump of f, e.g. contact onset, not a stiffness)
///  dropped (2 size + 1 evaluations of f, counted in rhs_evals;
///  jacobian_evals counts the estimates), G(h) the
///  scheme's one-step map of y' = J y (linearisedStep), and the sub-step h
///  is stable when the spectral radius rho(G(h / kStabilityMargin)) <= 1 +
///  1e-6, i.e. h is at most kStabilityMargin times the linear stability
///  limit h_stab. For a spring k on a mass m (omega = sqrt(k/m)) this is
///  h omega <= 0.8 x 2 for symplectic Euler and <= 0.8 x 2 sqrt 2 for RK4.
///  Substep takes the smallest n >= ceil(span / max_substep) that passes,
///  at most kMaxAutoSubsteps per advance. A mode that grows in the exact
///  solution (max Re lambda(J) > 0) may grow by exp(h max Re lambda).
inline constexpr double kStabilityMargin = 0.8;
inline constexpr long kMaxAutoSubsteps = 1000000;

/// The shared sub-stepping: [t0, t1] is cut into ceil((t1 - t0) / max_substep)
/// equal sub-steps (or more, see StiffnessCheck) and `step` is applied to each.
class SubSteppingIntegrator : public OdeIntegrator {
 public:
  /// Throws std::invalid_argument unless max_substep is positive and finite.
  explicit SubSteppingIntegrator(double max_substep, StiffnessCheck check = StiffnessCheck::Off);

  void advance(const Rhs& f, double t0, double t1, Eigen::VectorXd& y) final;
  const IntegratorStats& stats() const final { return stats_; }
  void restoreStats(const IntegratorStats& s) final { stats_ = s; }
  /// The last advance's sub-step count: the stiffness check starts from it,
  /// so a resumed run must too.
  void saveCarriedState(NamedState& out) const final { out.put("integrator.last_substeps", {double(last_substeps_)}); }
  void restoreCarriedState(const NamedState& in) final {
    last_substeps_ = static_cast<long>(in.scalar("integrator.last_substeps"));
  }
  double maxSubstep() const { return max_substep_; }
  StiffnessCheck stiffnessCheck() const { return check_; }
  /// Sub-steps of the last advance call (more than ceil(span / max_substep)
  /// when StiffnessCheck::Substep had to add some).
  long lastSubsteps() const { return last_substeps_; }
  /// Largest stable sub-step of the linearisation at the start of the last
  /// advance (0: not checked, infinity: stable at any h tried).
  double lastStabilityLimit() const { return last_h_stab_; }

  /// The scheme's one-step map for the linear system y' = J y with step h.
  virtual Eigen::MatrixXd linearisedStep(const Eigen::MatrixXd& J, double h) const = 0;

 protected:
  /// One sub-step of size h from t. Implementations call `eval`, not f, so
  /// evaluations are counted and size-checked in one place.
  virtual void step(const Rhs& f, double t, double h, Eigen::VectorXd& y) = 0;
  /// Called once per advance, before any step, with the state size.
  virtual void prepare(Eigen::Index /*size*/) {}
  void eval(const Rhs& f, double t, const Eigen::VectorXd& y, Eigen::VectorXd& ydot);

 private:
  /// Applies the StiffnessCheck rule to n0 sub-steps over [t0, t0 + span].
  long checkedSubsteps(const Rhs& f, double t0, double span, long n0, const Eigen::VectorXd& y);
  bool stable(const Eigen::MatrixXd& J, double growth, double h) const;

  double max_substep_;
  StiffnessCheck check_;
  IntegratorStats stats_;
  long last_substeps_ = 0;
  double last_h_stab_ = 0.0;
  Eigen::VectorXd f0_, f1_, yp_;  // scratch of the Jacobian estimate
};

/// Semi-implicit (symplectic) Euler on the [q, v] split of ode_integrator.hpp:
///   v_{k+1} = v_k + h a(t_k, q_k, v_k),  q_{k+1} = q_k + h v_{k+1}.
/// First order, one evaluation per step, and for Hamiltonian systems the
/// energy error stays bounded instead of drifting. The v part of ydot is not
/// used: q' = v is assumed. Throws std::invalid_argument for an odd state.
class SymplecticEuler final : public SubSteppingIntegrator {
 public:
  using SubSteppingIntegrator::SubSteppingIntegrator;
  std::string name() const override { return "symplectic_euler"; }
  /// With a = A_q q + A_v v (the lower block rows of J):
  ///   [q; v] -> [I + h^2 A_q, h (I + h A_v); h A_q, I + h A_v] [q; v].
  Eigen::MatrixXd linearisedStep(const Eigen::MatrixXd& J, double h) const override;

 private:
  void prepare(Eigen::Index size) override;
  void step(const Rhs& f, double t, double h, Eigen::VectorXd& y) override;
  Eigen::VectorXd ydot_;
};

/// Classic fourth-order Runge-Kutta, four evaluations per step.
class Rk4 final : public SubSteppingIntegrator {
 public:
  using SubSteppingIntegrator::SubSteppingIntegrator;
  std::string name() const override { return "rk4"; }
  /// I + Z + Z^2/2 + Z^3/6 + Z^4/24 with Z = h J.
  Eigen::MatrixXd linearisedStep(const Eigen::MatrixXd& J, double h) const override;

 private:
  void prepare(Eigen::Index size) override;
  void step(const Rhs& f, double t, double h, Eigen::VectorXd& y) override;
  Eigen::VectorXd k1_, k2_, k3_, k4_, tmp_;
};

}  // namespace mps2d::integrators
