#pragma once
// Time integrators for the floating-body equations of motion. The body model
// freezes the fluid force over one fluid time step and asks an integrator to
// carry its state across that step, so the interface is "advance from t0 to
// t1", not "take one step": each scheme decides its own internal stepping.
#include <Eigen/Core>

#include <functional>
#include <cstddef>
#include <string>
#include <vector>

#include "core/named_state.hpp"

namespace mps2d::integrators {

/// Right-hand side of y' = f(t, y). `ydot` arrives already sized like `y`
/// and must keep that size.
///
/// State convention: a second-order mechanical system with n generalised
/// coordinates stores y = [q_0..q_{n-1}, v_0..v_{n-1}] (size 2n) and
/// ydot = [v, a]. Schemes that treat positions and velocities differently
/// (symplectic Euler) rely on this split and on q' being exactly v; the
/// others see only a generic first-order system.
using Rhs = std::function<void(double t, const Eigen::VectorXd& y, Eigen::VectorXd& ydot)>;

/// Work counters summed over the integrator's whole life (all advance calls),
/// so a run can report what the body dynamics cost. Counters a scheme has no
/// notion of stay zero.
struct IntegratorStats {
  long steps = 0;                  ///< internal steps (explicit: sub-steps)
  long rhs_evals = 0;              ///< calls of the user right-hand side
  long error_test_failures = 0;    ///< rejected steps (adaptive schemes)
  long nonlinear_iterations = 0;   ///< implicit schemes
  /// Jacobian estimates: CVODE BDF's difference quotients, and the explicit
  /// schemes' stiffness check (explicit_schemes.hpp, one per advance).
  long jacobian_evals = 0;

  std::string summary() const;
};

class OdeIntegrator {
 public:
  virtual ~OdeIntegrator();

  /// The registry name of the scheme ("rk4", "cvode_bdf", ...).
  virtual std::string name() const = 0;

  /// Advances `y` in place from t0 to t1 (requires t1 > t0). Throws
  /// std::invalid_argument for bad arguments, std::runtime_error if the
  /// solver fails, and rethrows whatever `f` throws.
  virtual void advance(const Rhs& f, double t0, double t1, Eigen::VectorXd& y) = 0;

  virtual const IntegratorStats& stats() const = 0;

  /// Sets the work counters (resuming a checkpointed run).
  virtual void restoreStats(const IntegratorStats& s) = 0;

  /// Checkpoints: the counters as fields "integrator.steps",
  /// "integrator.rhs_evals", "integrator.error_test_failures",
  /// "integrator.nonlinear_iterations" and "integrator.jacobian_evals"
  /// (counts as doubles: exact below 2^53), then saveCarriedState's fields.
  void saveState(NamedState& out) const;
  /// Restores what saveState wrote; throws std::runtime_error naming a
  /// missing or mis-sized field.
  void restoreState(const NamedState& in);

  /// State carried from one advance call to the next besides the counters,
  /// for checkpoints: a resumed run must continue bit for bit. The explicit
  /// schemes' scratch vectors are overwritten by every sub-step, but their
  /// stiffness check starts from the last sub-step count: that one value,
  /// "integrator.last_substeps". CVODE is re-initialised at every call
  /// (CVodeReInit: order 1, history and counters cleared) but may start from
  /// the step size the previous call ended with (CvodeSettings::reuse_step):
  /// that one value, "integrator.next_step" [s]. The fields are fixed per
  /// scheme, whatever the settings.
  virtual void saveCarriedState(NamedState& /*out*/) const {}
  /// Reads what saveCarriedState wrote.
  virtual void restoreCarriedState(const NamedState& /*in*/) {}
};

}  // namespace mps2d::integrators
