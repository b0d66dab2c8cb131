#pragma once
// CVODE (SUNDIALS 6) behind the OdeIntegrator interface. The SUNDIALS C
// headers stay in the .cpp so body models that only hold an OdeIntegrator do
// not inherit their macros and C types.
#include "integrators/ode_integrator.hpp"

#include <memory>

namespace mps2d::integrators {

enum class CvodeMethod {
  /// CV_ADAMS with fixed-point iteration: for non-stiff bodies.
  Adams,
  /// CV_BDF with Newton iteration, dense direct linear solver and a
  /// finite-difference Jacobian: for stiff moorings, springs and dampers.
  Bdf,
};

/// No defaults here: they live in IntegratorOptions only.
struct CvodeSettings {
  double rtol;
  double atol;
  long max_steps;  ///< CVODE mxstep, per advance call
  /// Start each advance with the step size the previous one ended with
  /// (CVodeGetCurrentStep -> CVodeSetInitStep) instead of CVODE's own
  /// initial-step estimate.
  bool reuse_step;
};

/// The fluid force changes between advance calls, so each call restarts
/// CVODE (CVodeReInit at order 1 plus a stop time at t1) instead of
/// continuing the previous history. The CVODE memory itself is created on
/// the first call and re-created only if the state size changes.
///
/// Step reuse: CVodeReInit forgets the step size too, so every call would
/// begin with CVODE's initial-step estimate (a short order-1 step, grown
/// again over several steps). With reuse_step the step size CVODE would
/// have tried next when the previous call stopped (CVodeGetCurrentStep) is
/// handed to CVodeSetInitStep; CVODE's error test still rejects and shrinks
/// it if the new fluid force makes it too long. That value is the carried
/// state (saveCarriedState) and is kept whether or not reuse_step is on.
///
/// On failure advance throws std::runtime_error naming the CVODE function,
/// its return flag and t, and leaves y unchanged. rhs_evals in stats()
/// includes the evaluations spent on the difference-quotient Jacobian.
class CvodeIntegrator final : public OdeIntegrator {
 public:
  /// Throws std::invalid_argument for non-positive tolerances or max_steps.
  CvodeIntegrator(CvodeMethod method, const CvodeSettings& settings);
  ~CvodeIntegrator() override;
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  std::string name() const override;
  void advance(const Rhs& f, double t0, double t1, Eigen::VectorXd& y) override;
  const IntegratorStats& stats() const override { return stats_; }
  void restoreStats(const IntegratorStats& s) override { stats_ = s; }
  void saveCarriedState(NamedState& out) const override { out.put("integrator.next_step", {next_step_}); }
  void restoreCarriedState(const NamedState& in) override { next_step_ = in.scalar("integrator.next_step"); }
  /// The step size the last advance ended with (0 before the first).
  double nextStep() const { return next_step_; }

 private:
  struct Solver;  // the SUNDIALS objects, see cvode_integrator.cpp
  CvodeMethod method_;
  CvodeSettings settings_;
  IntegratorStats stats_;
  double next_step_ = 0.0;
  std::unique_ptr<Solver> solver_;
};

}  // namespace mps2d::integrators
