#pragma once
// Motion constraints of a rigid body (OpenFOAM sixDoF style: separate from
// the model that finds the motion): a fixed hinge, locks on x, y and
// rotation, and a hold in time (release_time). Both body models ask this
// class what motion is allowed.
//
// The hold. A new scene's lattice is not in equilibrium at t = 0: the
// particle pressures of the first steps are the solver's transient, not the
// hydrostatics (the number density of a fresh lattice next to a free surface
// and the first pressure solves ring for a few tenths of a second), and a body
// free from t = 0 takes that ringing as a load (a box in still water sank
// 8 mm in 0.05 s, its hull force peaking near 4 times its weight). Particle
// codes offer a settling phase with the body fixed before it is let go
// (DualSPHysics' FtPause: the floating bodies are frozen for a warm-up time
// at the start of the simulation). Here the
// body is held at its initial state over every step that starts before
// release_time; the models still compute and record its hydrodynamic load,
// so the series shows the settling the body was spared.
#include <optional>

#include "core/floating_body.hpp"

namespace mps2d::bodies {

struct ConstraintSpec {
  std::optional<Vec2> hinge;  ///< fixed point the body rotates about [m]
  bool lock_x = false, lock_y = false, lock_rotation = false;
  /// The body is held at its initial state (at rest) over every step that
  /// starts at t < release_time, and moves from the first step starting at
  /// or after it: the release is on a step boundary, at most one time step
  /// late (exact when release_time is a snapshot time, which the stepper
  /// lands on). 0: free from the start [s].
  double release_time = 0.0;
};

class MotionConstraints {
 public:
  /// `initial` fixes the hinge arm: the body-frame vector from hinge to
  /// centre, R(-theta_0) (c_0 - h), which rotation keeps.
  MotionConstraints(const ConstraintSpec& spec, const RigidState& initial);

  const ConstraintSpec& spec() const { return spec_; }
  bool hinged() const { return spec_.hinge.has_value(); }
  const Vec2& hinge() const { return *spec_.hinge; }
  /// No motion allowed at all.
  bool fixed() const;
  /// Held at rest over a step starting at t (t < release_time).
  bool heldAt(double t) const { return t < spec_.release_time; }

  /// Centre of a hinged body at angle theta: h + R(theta) arm.
  Vec2 hingedCentre(double theta) const;

  /// Projects a rigid velocity (T, omega) of a body with centre c onto the
  /// allowed motion: with a hinge T becomes omega k x (c - h); a lock zeroes
  /// its component.
  void projectVelocity(const Vec2& centre, Vec2& T, double& omega) const;

  /// Zeroes the locked components of a centre acceleration and angular
  /// acceleration (free body; a hinged body has one coordinate).
  void projectAcceleration(Vec2& a, double& alpha) const;

  /// Makes a state consistent with the constraints: the centre of a hinged
  /// body from its angle, locked coordinates at their values in `reference`,
  /// velocities projected.
  void enforce(RigidState& s, const RigidState& reference) const;

 private:
  ConstraintSpec spec_;
  Vec2 arm_{0, 0};
};

/// The force per unit depth [N/m] a hinge exerts on its body, from Newton's
/// law for the centre (eq 14 with the reaction among the loads):
///   m a_c = F_fluid + m g + F_r + R   =>   R = m a_c - F_fluid - m g - F_r,
/// F_fluid the hydrodynamic force, F_r the restraints' force (all per unit
/// depth). A body at rest in no fluid: R = -m g (the hinge carries its weight).
Vec2 hingeReaction(double mass, const Vec2& centre_acceleration, const Vec2& fluid_force, const Vec2& gravity,
                   const Vec2& restraint_force);

/// Acceleration of a point at r = c - h from a fixed hinge on a body turning
/// at omega with angular acceleration alpha: alpha k x r - omega^2 r.
Vec2 hingedAcceleration(const Vec2& r, double omega, double alpha);

}  // namespace mps2d::bodies
