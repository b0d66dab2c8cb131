#pragma once
// The keys every rigid-body model shares in a [body.NAME] section:
// geometry, density, initial motion, constraints and restraints. Each
// model's own keys (the equation of motion's integrator) are added in
// registry.cpp.
#include <string>
#include <vector>

#include "bodies/constraints.hpp"
#include "bodies/restraints.hpp"
#include "bodies/rigid_body.hpp"
#include "bodies/wall_contact.hpp"
#include "config/options.hpp"

namespace mps2d::bodies {

struct BodySpec {
  RectangleSpec shape;
  ConstraintSpec constraints;
  std::vector<SpringSpec> springs;
  std::vector<SpringSpec> moorings;  ///< tension-only lines (TensionLine), after `hold`
  double linear_damping = 0.0;   ///< [N s/m per m of depth]
  double angular_damping = 0.0;  ///< [N m s per m of depth]
  bool wall_contact = true;            ///< body-wall contact (wall_contact.hpp)
  double contact_stiffness = 0.0;      ///< [N/m per m of depth]; 0: automatic
  double contact_damping_ratio = 0.5;  ///< of critical
  /// The contact the body makes (buildBody fills it from the scene's static
  /// solids); no solids: no contact.
  WallContactSpec contact;

  /// The restraint objects of this spec (springs, mooring lines with
  /// columns mooring1_T, mooring2_T, ..., then dampers) and, when wall_contact
  /// is on and contact.solids is not empty, the wall contact (columns
  /// contact_Fx, contact_Fy).
  Restraints makeRestraints() const;
};

/// Declares prefix.{model, x, y, width, height, angle, density, vx, vy,
/// omega, hinge_x, hinge_y, lock_x, lock_y, lock_rotation, release_time, springs,
/// moorings, hold, linear_damping, angular_damping, wall_contact,
/// contact_stiffness, contact_damping_ratio}.
///
/// `hold` picks which of the declared holds act, so that one scene can
/// offer a hinged and a moored variant of the same body (the flume's
/// breakwater, seed section 3.2): `declared` (every hinge and mooring line
/// given), `hinge` (the hinge only; the mooring lines are not made),
/// `moorings` (the lines only; the hinge is not made), `free` (neither).
/// Springs and dampers act in every case.
void declareRigidBodyOptions(po::options_description& d, const std::string& prefix);

/// Valid values of `hold`.
std::vector<std::string> holdNames();

/// Reads and checks those keys (InputError naming file, key and value).
BodySpec readRigidBodyOptions(const po::variables_map& vm, const OptionSource& src, const std::string& prefix,
                              double l0);

}  // namespace mps2d::bodies
