#include "bodies/constraints.hpp"

#include "bodies/rigid_math.hpp"

namespace mps2d::bodies {

MotionConstraints::MotionConstraints(const ConstraintSpec& spec, const RigidState& initial) : spec_(spec) {
  if (hinged()) arm_ = rotate(initial.centre - hinge(), -initial.angle);
}

bool MotionConstraints::fixed() const {
  return spec_.lock_rotation && (hinged() || (spec_.lock_x && spec_.lock_y));
}

Vec2 MotionConstraints::hingedCentre(double theta) const { return hinge() + rotate(arm_, theta); }

void MotionConstraints::projectVelocity(const Vec2& centre, Vec2& T, double& omega) const {
  if (spec_.lock_rotation) omega = 0.0;
  if (hinged()) {
    T = rotationVelocity(omega, centre - hinge());
    return;
  }
  if (spec_.lock_x) T.x() = 0.0;
  if (spec_.lock_y) T.y() = 0.0;
}

void MotionConstraints::projectAcceleration(Vec2& a, double& alpha) const {
  if (spec_.lock_rotation) alpha = 0.0;
  if (spec_.lock_x) a.x() = 0.0;
  if (spec_.lock_y) a.y() = 0.0;
}

void MotionConstraints::enforce(RigidState& s, const RigidState& reference) const {
  if (spec_.lock_rotation) s.angle = reference.angle;
  if (hinged()) {
    s.centre = hingedCentre(s.angle);
  } else {
    if (spec_.lock_x) s.centre.x() = reference.centre.x();
    if (spec_.lock_y) s.centre.y() = reference.centre.y();
  }
  projectVelocity(s.centre, s.velocity, s.angular_velocity);
}

Vec2 hingeReaction(double mass, const Vec2& centre_acceleration, const Vec2& fluid_force, const Vec2& gravity,
                   const Vec2& restraint_force) {
  return mass * centre_acceleration - fluid_force - mass * gravity - restraint_force;
}

Vec2 hingedAcceleration(const Vec2& r, double omega, double alpha) {
  return rotationVelocity(alpha, r) - omega * omega * r;
}

}  // namespace mps2d::bodies
