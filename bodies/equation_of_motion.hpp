#pragma once
// The equation-of-motion body of Sueyoshi (seed section 2.7, eqs 14-17,
// Fig. 7). The outer ring of body particles is Kind::Body, Role::Boundary:
// it takes part in the pressure equation like a wall. The particles inside
// are Role::Dummy: they only fill the number density of the ring. Neither is
// moved by the fluid step.
//
// At the end of each step the model
//  1. integrates the pressures of the step over the hull (eqs 16-17, outward
//     normals, pressure at the particle or carried to the face, see
//     hull_pressure.hpp) to the hydrodynamic force F and the moment M about
//     the centre;
//  2. integrates eqs 14-15 over [t^n, t^{n+1}] with F and M frozen:
//        m dv/dt = F + m g + F_r(state),  I dOmega/dt = M + M_r(state),
//     where F_r, M_r are the restraints evaluated inside the right-hand side
//     (state dependent, so a stiff mooring is a stiff ODE for cvode_bdf).
//     State y = [x, y, theta, vx, vy, omega]; a locked coordinate has zero
//     acceleration. With a hinge at h there is one coordinate, y = [theta,
//     omega], with I_h = I + m |c - h|^2 and moments about h:
//        I_h dOmega/dt = M_h + ((c - h) x m g).k + M_r,h,
//     M_h = M + ((c - h) x F).k frozen at the start-of-step geometry;
//  3. for a hinged body, finds the force the hinge exerts (constraints.hpp,
//     hingeReaction) at the new state from Newton's law for the centre,
//        R = m a_c - F - m g - F_r,  a_c = alpha k x (c - h) - omega^2 (c - h),
//     alpha the right-hand side of step 2 at the new state (F frozen);
//  4. places the particles rigidly at the new state (and writes the step's
//     rigid acceleration to Particles::acc: the core extrapolates pressure
//     onto dummies with dP/dn = rho (g - a).n).
// Held (body.NAME.release_time, constraints.hpp): over a step starting
// before release_time step 1 is taken (the load, filtered as usual, is
// recorded), steps 2-3 are not: the body stays at its initial state, at
// rest, and a hinged body's reaction is the whole hold, R = -F - m g - F_r.
//
// The integrator is any OdeIntegrator (integrators/registry.hpp), picked in
// the scene by body.NAME.integrator.scheme.
//
// The added-mass limit. F of step 1 is the fluid's answer to the
// motion of the previous step, so for a light body the scheme behaves like
// m a^{n+1} = -m_a a^n + ...: the error grows by -m_a/m a step and the run
// diverges once the fluid's added mass m_a exceeds m (Foerster, Wall & Ramm
// 2007, CMAME 196:1278, "artificial added mass instabilities in sequential
// staggered coupling"). With body.NAME.added_mass on, step 2 puts an estimate
// M_a of the added mass on both sides (the added-mass correction of the
// Newton-Euler equations in the added-mass partitioned (AMP) schemes: Banks,
// Henshaw, Schwendeman & Tang, "A stable partitioned FSI algorithm for rigid
// bodies and incompressible flow. Part I", JCP 343 (2017), and Banks,
// Henshaw & Sjoegreen, "A stable FSI algorithm for light rigid bodies in
// compressible flow", JCP (2013); here with an a-priori diagonal M_a in
// place of their added-mass tensors from the fluid's discrete impedance.
// Benchmarks/added_mass_limit measures the limit and what this moves):
//    (M + M_a) a = F + m g + F_r(state) + M_a a^n,
// a^n the body's mean acceleration over the previous step. The error now
// grows by (M_a - m_a)/(m + M_a), below 1 in size for every M_a > (m_a - m)/2,
// and the equation is unchanged wherever a = a^n (steady state: the same
// equilibrium, bit for bit the same forces). AddedMass holds M_a in the body
// frame (sway, heave, roll); it is turned with the body into the world frame.
#include <Eigen/Dense>
#include <memory>
#include <string>

#include "bodies/body_series.hpp"
#include "bodies/constraints.hpp"
#include "bodies/hull_pressure.hpp"
#include "bodies/restraints.hpp"
#include "bodies/rigid_body.hpp"
#include "core/floating_body.hpp"
#include "config/options.hpp"
#include "integrators/ode_integrator.hpp"

namespace mps2d::bodies {

/// Diagonal added mass in the body frame, per unit depth: sway (body x)
/// [kg/m], heave (body y) [kg/m], roll [kg m]. All zero: no correction.
struct AddedMass {
  double sway = 0.0, heave = 0.0, roll = 0.0;
  bool any() const { return sway != 0.0 || heave != 0.0 || roll != 0.0; }
};

/// An a-priori added mass of a rectangle B = width by H = height in
/// unbounded fluid, from the plates of its projections (Newman, Marine
/// Hydrodynamics, 1977, sec. 4.13: an ellipse with semi-axis b across the
/// motion has rho pi b^2; a plate of half-width a turning about its centre
/// rho pi a^4 / 8):
///   heave rho pi B^2 / 4,  sway rho pi H^2 / 4,  roll rho pi max(B, H)^4 / 128.
/// It does not depend on the draft. For a body floating in the surface the
/// high-frequency heave value is half of this (the free surface, phi = 0,
/// halves it); walls and a shallow bottom raise all three. It errs high on
/// purpose: an M_a above the fluid's m_a only leaves a slow negative damping
/// of rate (M_a - m_a) dt w^2 / (2 (m + m_a)) (tests/test_added_mass.cpp),
/// one below (m_a - m)/2 diverges.
AddedMass addedMassEstimate(const RectangleSpec& shape, double fluid_density);

/// body.NAME.added_mass: `off` (0), `estimate` (1) or a number c >= 0, the
/// factor on addedMassEstimate. Throws InputError naming the key otherwise.
double parseAddedMassFactor(const std::string& value, const OptionSource& src, const std::string& key);

class EquationOfMotionBody final : public FloatingBody {
 public:
  /// `body` must already own its particles (RigidBody::setParticles).
  /// hull.gravity is replaced by the step's gravity in endStep.
  EquationOfMotionBody(std::string name, RigidBody body, const ConstraintSpec& constraints, Restraints restraints,
                       std::unique_ptr<integrators::OdeIntegrator> integrator, const HullPressureSettings& hull);

  const std::string& name() const override { return name_; }
  std::string model() const override { return "equation_of_motion"; }
  void beginStep(double time) override;
  void endStep(BodyStepContext& ctx) override;
  const RigidState& state() const override { return body_.state(); }
  std::vector<std::string> seriesColumns() const override;
  std::vector<std::string> seriesUnits() const override;
  void appendSeries(std::vector<double>& row) const override;
  std::vector<Quantity> properties() const override { return rigidProperties(body_, &restraints_); }
  /// The rigid body's fields (RigidBody::saveState), the last step's
  /// "hydro_force" [N/m] (2), "hydro_moment" [N m/m] (with a force filter:
  /// the filter's state) and "hinge_reaction" [N/m] (2), the integrator's
  /// "integrator.*" (OdeIntegrator::saveState), with an added mass
  /// "added_mass_accel" (a^n: x, y [m/s^2], theta [rad/s^2]), and with a
  /// force filter "force_filter_started" (1: it has its first load, else 0).
  void saveState(NamedState& out) const override;
  void restoreState(const NamedState& in) override;

  /// Eqs 16-17 from the pressures now on the body's surface particles.
  Load hullLoad(const Particles& p, const Vec2& gravity) const;
  /// Eqs 14-15 over [t0, t1] with the hydrodynamic load `hydro` frozen
  /// (moment about the centre of state0). Moves the state, not the particles.
  void advance(const Load& hydro, const Vec2& gravity, double t0, double t1);

  const RigidBody& body() const { return body_; }
  const MotionConstraints& constraints() const { return constraints_; }
  /// Hydrodynamic load of the last step (moment about the centre).
  const Load& hydrodynamicLoad() const { return hydro_; }
  /// Force the hinge exerts on the body at the end of the last step [N/m]
  /// (zero without a hinge).
  const Vec2& hingeReaction() const { return reaction_; }
  /// Step 3 of the header: the hinge reaction at state s with the
  /// hydrodynamic load `hydro` (moment about the centre of state0).
  Vec2 hingeReactionAt(const RigidState& s, const Load& hydro, const Vec2& gravity) const;
  const integrators::OdeIntegrator& integrator() const { return *integrator_; }
  /// "SCHEME: steps=... rhs_evals=..." for the run report.
  std::string integratorSummary() const;

  /// The added-mass estimate M_a of the header (body frame); all zero (the
  /// default) is the plain eqs 14-15. Negative values throw
  /// std::invalid_argument.
  void setAddedMass(const AddedMass& ma);
  const AddedMass& addedMass() const { return ma_; }
  /// Time constant tau of a first-order low-pass on the hull load of eqs
  /// 16-17 before it enters eqs 14-15, L += dt/(tau + dt) (L_step - L), from
  /// the first step's load (0: off, the default, the load of the step
  /// itself). The force is what the body and its series see. It is against
  /// the high-frequency part of the hull pressure's noise
  /// (docs/pressure.md); it lags a motion of period T by atan(2 pi tau / T)
  /// (RigidBody::phaseLagDegrees). tau < 0 or not finite throws
  /// std::invalid_argument.
  void setForceFilter(double tau);
  double forceFilter() const { return force_tau_; }
  /// a^n of the header: the mean acceleration of the last step
  /// (x, y [m/s^2], theta [rad/s^2]); kept only with an added mass.
  const Eigen::Vector3d& lastAcceleration() const { return a_last_; }

 private:
  /// advance() about a fixed hinge (one coordinate) and for a free body
  /// (three, with the locks); both from s0 into s.
  void advanceHinged(const Load& hydro, const Vec2& gravity, double t0, double t1, const RigidState& s0,
                     RigidState& s);
  void advanceFree(const Load& hydro, const Vec2& gravity, double t0, double t1, const RigidState& s0,
                   RigidState& s);
  /// The added-mass system of a free body, frozen over a step.
  struct AddedMassSystem {
    Eigen::Matrix3d Ainv;
    Eigen::Vector3d lag;
    bool locked[3] = {false, false, false};
  };
  AddedMassSystem addedMassSystem() const;

  std::string name_;
  RigidBody body_;
  MotionConstraints constraints_;
  Restraints restraints_;
  std::unique_ptr<integrators::OdeIntegrator> integrator_;
  std::vector<HullFace> faces_;
  HullPressureSettings hull_;
  Load hydro_;
  double force_tau_ = 0.0;
  bool have_load_ = false;  ///< the filter has its first load (with force_tau_ > 0 only)
  Vec2 reaction_{0, 0};
  Eigen::VectorXd y_;
  AddedMass ma_;
  Eigen::Vector3d a_last_ = Eigen::Vector3d::Zero();  ///< a^n, updated by advance
  Eigen::Vector3d a_lag_ = Eigen::Vector3d::Zero();   ///< a^n of the step in progress
  bool held_ = false;  ///< this step is held (set by beginStep from the time)

  void holdStep(BodyStepContext& ctx);

  /// M_a in the world frame at the start-of-step angle, 3x3 over (x, y,
  /// theta), and the added inertia about the hinge (k x r).M_a (k x r) +
  /// I_a, r = c0 - h.
  Eigen::Matrix3d worldAddedMass() const;
  double hingeAddedInertia() const;

  /// Angular acceleration of a hinged body at state st (eq 15 about the
  /// hinge), the fluid moment about the hinge M_h frozen.
  double hingedAlpha(const RigidState& st, double M_h, const Vec2& gravity) const;
};

}  // namespace mps2d::bodies
