#pragma once
// The rigid part shared by every body model: a rectangle of solid particles
// (geometry, mass, moment of inertia, reference shape), its RigidState and
// the state at the start of the step, and the rigid placement of its
// particles. It knows nothing of how the motion is found (that is the model).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/floating_body.hpp"
#include "core/named_state.hpp"
#include "core/particles.hpp"

namespace mps2d::bodies {

/// A rectangle body as the scene gives it (per unit depth).
struct RectangleSpec {
  Vec2 centre{0, 0};         ///< [m]
  double width = 0.0;        ///< [m], a whole number of l0
  double height = 0.0;       ///< [m], a whole number of l0
  double angle = 0.0;        ///< initial angle, counter-clockwise [rad]
  double density = 0.0;      ///< [kg/m^3]
  Vec2 velocity{0, 0};       ///< initial centre velocity [m/s]
  double angular_velocity = 0.0;  ///< initial [rad/s], counter-clockwise
};

class RigidBody {
 public:
  /// Lays the rectangle on a lattice of spacing l0 in its own frame: particle
  /// (i, j) sits at ((i + 1/2) l0 - W/2, (j + 1/2) l0 - H/2), so a body whose
  /// edges lie on the scene's lattice lines (tank walls and water sit at
  /// x0 + (i + 1/2) l0) covers water lattice points exactly.
  /// Throws std::invalid_argument unless W and H are positive multiples of l0.
  RigidBody(const RectangleSpec& spec, double l0);

  /// Reference shape q_ref (body frame, about the centroid); particle k of
  /// the body is lattice point (column(k), row(k)).
  const std::vector<Vec2>& referenceShape() const { return q_ref_; }
  long columns() const { return nx_; }
  long rows() const { return ny_; }
  long column(std::size_t k) const { return static_cast<long>(k) % nx_; }
  long row(std::size_t k) const { return static_cast<long>(k) / nx_; }
  /// 0 for the outermost ring of particles, 1 for the next, ...
  long layer(std::size_t k) const;
  double l0() const { return l0_; }
  const RectangleSpec& spec() const { return spec_; }

  /// m = rho_b W H per unit depth [kg/m].
  double mass() const { return mass_; }
  /// I_zz = m (W^2 + H^2)/12 about the centroid per unit depth [kg m].
  double inertia() const { return inertia_; }
  /// Sum of |q_ref|^2 of the lattice times the particle mass: I of the
  /// particle set (eq 21 with masses), m (W^2 + H^2 - 2 l0^2)/12. The passive
  /// model conserves this one.
  double latticeInertia() const { return lattice_inertia_; }
  /// Sum of |q_ref|^2 over the lattice (eq 21 on the rigid shape) [m^2].
  double latticeSumQ2() const { return sum_q2_; }

  RigidState& state() { return state_; }
  const RigidState& state() const { return state_; }
  const RigidState& state0() const { return state0_; }
  /// state0 <- state (start of a step, OpenFOAM's newTime()).
  void newStep() { state0_ = state_; }

  /// Indices of the body's particles in Particles, in reference-shape order.
  const std::vector<std::size_t>& particles() const { return index_; }
  void setParticles(std::vector<std::size_t> index);

  /// World position of reference point k for a state: c + R(theta) q_ref_k.
  Vec2 positionOf(std::size_t k, const RigidState& s) const;
  /// Rigid velocity at a world point x: v + omega k x (x - c).
  static Vec2 velocityAt(const RigidState& s, const Vec2& x);

  /// Places every particle rigidly from the current state:
  /// pos_k = c + R(theta) q_ref_k, vel_k = v + omega k x (pos_k - c).
  /// The shape is rebuilt from q_ref each time, so it can never drift.
  /// With dt > 0 it also writes the rigid acceleration,
  /// acc_k = a + alpha k x q - omega^2 q, q = pos_k - c, that the core's wall
  /// condition for dummies (dP/dn = rho (g - a).n) needs; dt = 0 writes zero.
  /// a and alpha are the step's (v - v0)/dt and (omega - omega0)/dt passed
  /// through a first-order low-pass of time constant tau
  /// (accelerationFilter(), default kAccelerationFilter; 0: unfiltered):
  /// the raw step-to-step value is dominated by the MPS pressure noise, and
  /// fed back through the dummies it biased the floating equilibrium (a
  /// barge floated 0.14 l0 high). The filter lags a motion of period T by
  /// atan(2 pi tau/T) plus dt/2 of the step difference (phaseLagDegrees).
  void place(Particles& p, double dt = 0.0);
  /// 0.01 s: lags 5.4 deg at the barge's heave and roll period (0.7 s),
  /// 3.8 deg at the tank's 1 s; 0.02 s lagged 10.4 and 7.3 deg.
  static constexpr double kAccelerationFilter = 0.01;  ///< [s]
  double accelerationFilter() const { return tau_; }
  /// tau >= 0 [s]; throws std::invalid_argument otherwise.
  void setAccelerationFilter(double tau);
  /// Phase lag [deg] of the acceleration place() writes behind the true
  /// acceleration of a sinusoidal motion of period T sampled every dt: the
  /// step difference (centred at t - dt/2) and the discrete low-pass
  /// y += f (x - y), f = dt/(tau + dt).
  static double phaseLagDegrees(double tau, double period, double dt);

  /// Checkpoints: writes the fields "position" [m] (2), "angle" [rad],
  /// "velocity" [m/s] (2), "omega" [rad/s], the same four of state0 as
  /// "step_start.position" ... "step_start.omega", and the low-pass-filtered
  /// acceleration of place(), "filtered_accel" [m/s^2] (2) and
  /// "filtered_alpha" [rad/s^2]. Geometry and particle indices come from the
  /// scene and are not part of the state. restoreState reads them back;
  /// throws std::runtime_error naming a missing or mis-sized field.
  void saveState(NamedState& out) const;
  void restoreState(const NamedState& in);

 private:
  RectangleSpec spec_;
  double l0_;
  long nx_, ny_;
  std::vector<Vec2> q_ref_;
  double mass_, inertia_, lattice_inertia_, sum_q2_;
  RigidState state_, state0_;
  double tau_ = kAccelerationFilter;
  Vec2 accel_filtered_{0, 0};
  double alpha_filtered_ = 0.0;
  std::vector<std::size_t> index_;
};

}  // namespace mps2d::bodies
