#pragma once
// The passively moving solid of Koshizuka & Oka (seed section 2.7, eqs
// 18-23; S. Koshizuka, A. Nobe & Y. Oka 1998, Int. J. Numer. Meth. Fluids
// 26, 751). The body's particles are fluid particles of the body's density
// (Kind::Body, Role::Fluid): they go through the predictor, the pressure
// equation and the correction like water. At the end of the step the
// deformed particle set is projected onto a rigid motion (eqs 18-22) and the
// particles are put back rigidly with that motion (eq 23).
//
// Over a step of length dt the model:
//  1. fits T (eq 18), r_g (eq 22) and omega (eqs 19-21, see
//     rigid_projection.hpp for the sign of eq 19, and for why I of eq 21 is
//     taken on the rigid shape) to the particles;
//  2. with a hinge, projects onto rotation about the hinge instead,
//     omega = sum (r_i - h) x u_i / sum |r_i - h|^2; locked components are
//     zeroed;
//  3. adds the impulse of the restraints over dt, dt F/m and dt M/I, with m
//     and I of the particle set, the load taken at the start-of-step
//     position and the projected velocity (explicit: a stiff spring needs
//     dt sqrt(k/m) < 2);
//  4. advances angle += omega dt, centre = r_g (eq 22) plus dt times what
//     steps 2-3 changed in T, and rebuilds the particles from the reference
//     shape (so the shape never drifts), velocities the rigid field (eq 23)
//     and Particles::acc the rigid acceleration of the step.
// The hydrodynamic load for the series is the momentum change of the
// particle set before steps 2-3, without gravity:
//   F = m (T^{n+1} - T^n)/dt - m g,  M = I (omega^{n+1} - omega^n)/dt.
// A hinged body's hinge reaction (constraints.hpp, hingeReaction) is the
// rest of the step's momentum change: with a_c = (v^{n+1} - v^n)/dt the
// centre's acceleration over the step and F_r the restraint force of step 3,
//   R = m a_c - F - m g - F_r = m (v^{n+1} - T_fit)/dt - F_r,
// the impulse per step the projection onto rotation about the hinge applied.
#include <string>

#include "bodies/body_series.hpp"
#include "bodies/constraints.hpp"
#include "bodies/restraints.hpp"
#include "bodies/rigid_body.hpp"
#include "core/floating_body.hpp"

namespace mps2d::bodies {

class PassiveSolidBody final : public FloatingBody {
 public:
  /// `body` must already own its particles (RigidBody::setParticles).
  PassiveSolidBody(std::string name, RigidBody body, const ConstraintSpec& constraints, Restraints restraints);

  const std::string& name() const override { return name_; }
  std::string model() const override { return "passive_solid"; }
  void beginStep(double time) override;
  void endStep(BodyStepContext& ctx) override;
  const RigidState& state() const override { return body_.state(); }
  std::vector<std::string> seriesColumns() const override;
  std::vector<std::string> seriesUnits() const override;
  void appendSeries(std::vector<double>& row) const override;
  std::vector<Quantity> properties() const override { return rigidProperties(body_, &restraints_); }
  /// The rigid body's fields (RigidBody::saveState) and the last step's
  /// "hydro_force" [N/m] (2), "hydro_moment" [N m/m], "hinge_reaction" [N/m]
  /// (2) and "projection_loss" [W/m]: the series reports them.
  void saveState(NamedState& out) const override;
  void restoreState(const NamedState& in) override;

  const RigidBody& body() const { return body_; }
  const MotionConstraints& constraints() const { return constraints_; }
  /// Hydrodynamic load of the last step (moment about the centre).
  const Load& hydrodynamicLoad() const { return hydro_; }
  /// Force the hinge exerted on the body over the last step [N/m] (zero
  /// without a hinge).
  const Vec2& hingeReaction() const { return reaction_; }
  /// Rate at which the projection of eqs 18-22 took kinetic energy from the
  /// body's particles in the last step [W/m]: what the fluid step gave
  /// their deformation, sum m_i |u_i|^2 / 2 - (m |T|^2 + I omega^2) / 2,
  /// before constraints and restraints, over dt. The model's own
  /// dissipation: the water pushes the particles apart and together, and
  /// the averaging throws that motion away every step (series column
  /// projection_loss; docs/pressure.md).
  double projectionLoss() const { return projection_loss_; }

 private:
  std::string name_;
  RigidBody body_;
  MotionConstraints constraints_;
  Restraints restraints_;
  Load hydro_;
  Vec2 reaction_{0, 0};
  double projection_loss_ = 0.0;
  bool held_ = false;  ///< this step is held (set by beginStep from the time)

  void holdStep(BodyStepContext& ctx);
};

}  // namespace mps2d::bodies
