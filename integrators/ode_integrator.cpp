#include "integrators/ode_integrator.hpp"

#include <sstream>

namespace mps2d::integrators {

// Out of line so the vtable has a single home.
OdeIntegrator::~OdeIntegrator() = default;

void OdeIntegrator::saveState(NamedState& out) const {
  const IntegratorStats& st = stats();
  out.put("integrator.steps", {double(st.steps)});
  out.put("integrator.rhs_evals", {double(st.rhs_evals)});
  out.put("integrator.error_test_failures", {double(st.error_test_failures)});
  out.put("integrator.nonlinear_iterations", {double(st.nonlinear_iterations)});
  out.put("integrator.jacobian_evals", {double(st.jacobian_evals)});
  saveCarriedState(out);
}

void OdeIntegrator::restoreState(const NamedState& in) {
  IntegratorStats st;
  st.steps = static_cast<long>(in.scalar("integrator.steps"));
  st.rhs_evals = static_cast<long>(in.scalar("integrator.rhs_evals"));
  st.error_test_failures = static_cast<long>(in.scalar("integrator.error_test_failures"));
  st.nonlinear_iterations = static_cast<long>(in.scalar("integrator.nonlinear_iterations"));
  st.jacobian_evals = static_cast<long>(in.scalar("integrator.jacobian_evals"));
  restoreCarriedState(in);  // first: it may throw, and then the counters stay as they were
  restoreStats(st);
}

std::string IntegratorStats::summary() const {
  std::ostringstream s;
  s << "steps=" << steps << " rhs_evals=" << rhs_evals
    << " error_test_failures=" << error_test_failures
    << " nonlinear_iterations=" << nonlinear_iterations << " jacobian_evals=" << jacobian_evals;
  return s.str();
}

}  // namespace mps2d::integrators
