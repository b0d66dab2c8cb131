#pragma once
// The user-facing settings of a body's integrator, read from the scene under
// the body's prefix (e.g. "body.0.integrator.rtol").
#include "config/options.hpp"

#include <string>
#include <vector>

namespace mps2d::integrators {

/// The member initialisers are the option defaults (declareIntegratorOptions
/// uses them), so code that builds an integrator without a scene gets the
/// same behaviour as a scene that leaves the keys out.
struct IntegratorOptions {
  std::string scheme = "symplectic_euler";  ///< a name from integratorNames()
  double max_substep = 1e-3;  ///< [s] longest sub-step of the explicit schemes
  double rtol = 1e-6;         ///< CVODE relative tolerance
  double atol = 1e-9;         ///< CVODE absolute tolerance
  long max_steps = 5000;      ///< CVODE internal steps allowed per advance call
  /// Explicit schemes above their stability limit: "fail", "substep" or
  /// "off" (explicit_schemes.hpp, StiffnessCheck). Fail by default: neither
  /// a silent blow-up nor a silent 100-fold cost.
  std::string stiffness_check = "fail";
  /// CVODE starts each fluid step with the step size the last one ended with.
  bool reuse_step = false;
};

/// Values of stiffness_check, in the order of StiffnessCheck's help text.
std::vector<std::string> stiffnessCheckNames();

/// Declares prefix.{scheme, max_substep, rtol, atol, max_steps, stiffness_check,
/// reuse_step}.
void declareIntegratorOptions(boost::program_options::options_description& d,
                              const std::string& prefix);

/// Reads and checks the keys declared above; a bad value throws
/// mps2d::InputError naming file, key and value.
IntegratorOptions readIntegratorOptions(const boost::program_options::variables_map& vm,
                                        const mps2d::OptionSource& src, const std::string& prefix);

}  // namespace mps2d::integrators
