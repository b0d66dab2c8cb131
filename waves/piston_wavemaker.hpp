#pragma once
// Piston-type wavemaker of the seed's section 3.2: a rigid block of
// particles facing the water at +x (the face column Role::Boundary, the rest
// Role::Dummy behind it) translated in x by the piston motion of
// waves::PistonMotion,
//   X(t) = r(t) [(S/2) sin(omega t) + X2 sin(2 omega t)],
// the seed's eq 24 (A0 = S/2) with a half-cosine start ramp r(t) and,
// optionally, Madsen's (1971) second-order term X2 (waves/wave_theory.hpp has
// the theory, the references and the Biesel transfer function S = H / (H/S)).
// Every particle k of the block is set to
//   r_k = r_k,ref + X(t) e_x,  u_k = X'(t) e_x,  a_k = X''(t) e_x
// (m, m/s, m/s^2); the acceleration enters the wall condition of the
// pressure equation (dummy pressure dP/dn = rho (g - a).n, DummyPressure).
// A kinematic component in the manner of SPHinXsys' wave tank: position,
// velocity and acceleration are analytic functions of t, so the paddle never
// drifts however long the run.
#include <memory>
#include <string>
#include <vector>

#include "core/floating_body.hpp"
#include "wave_theory.hpp"

namespace mps2d {

/// d^2X/dt^2 of waves::pistonDisplacement [m/s^2], ramp included:
/// X'' = r'' f + 2 r' f' + r f'' with f the steady motion and
/// r'' = (pi / D)^2 / 2 cos(pi t / D) inside the ramp (D = ramp_time).
double pistonAcceleration(const waves::PistonMotion& m, double t);

class PistonWavemaker final : public KinematicDriver {
 public:
  /// `indices` are the block's particles, `reference` their positions at X = 0.
  PistonWavemaker(std::string name, std::vector<std::size_t> indices, std::vector<Vec2> reference,
                  waves::PistonMotion motion);
  const std::string& name() const override { return name_; }
  void apply(Particles& p, double t) const override;
  /// waves::pistonMaxSpeed: an upper bound of |X'(t)| over all t.
  double maxSpeed() const override;
  double displacement(double t) const { return waves::pistonDisplacement(m_, t); }
  double velocity(double t) const { return waves::pistonVelocity(m_, t); }
  double acceleration(double t) const { return pistonAcceleration(m_, t); }
  const waves::PistonMotion& motion() const { return m_; }
  const std::vector<std::size_t>& indices() const { return idx_; }

 private:
  std::string name_;
  std::vector<std::size_t> idx_;
  std::vector<Vec2> ref_;
  waves::PistonMotion m_;
};

/// Geometry of the paddle: a rectangle [x, x + width] x [y, y + height] of
/// particles at (x + (i + 1/2) l0, y + j l0), j = 0 .. height/l0 - 1, whose
/// `wall_layers` columns at +x (the wetted face) are wall particles and the
/// rest dummies standing behind them. The face needs floor(re_n) dummy
/// layers behind it for a full number density (Fig. 6), so width >=
/// (wall_layers + floor(re_n)) l0. The water is at +x only: the paddle's
/// back, top and bottom are dummies, so a dry back never becomes a
/// zero-pressure sink next to the wetted face. The rows are shifted down by
/// l0/2 from the lattice so that a paddle standing on the bed (y = 0) has its
/// bottom row on the bed line, half a spacing above the bed's wall row: no
/// gap under it lets water through to the dry side behind. (Measured at
/// l0 = 0.04 m: with the rows on the lattice, y + (j + 1/2) l0, water
/// leaked under the paddle within 2 s, drawn by the bed's wall particles
/// behind it, which are dry and so at P = 0; a paddle sunk into the bed,
/// overlapping its particles, blew up within 1.3 s.)
struct PistonGeometry {
  double x = 0.0, y = 0.0, width = 0.0, height = 0.0;  ///< [m]
  int wall_layers = 1;
};

/// Appends the paddle's particles to `p` (before any free fluid particle:
/// they are referred to by index), each dummy linked to the nearest wall
/// particle of the paddle (Particles::boundary_of), all of group `group` and
/// density `rho`, and returns the driver that moves them. Throws
/// std::invalid_argument when the geometry holds no particle.
std::unique_ptr<PistonWavemaker> addPistonWavemaker(Particles& p, const std::string& name,
                                                    const PistonGeometry& geom, const waves::PistonMotion& motion,
                                                    double l0, double rho, std::int32_t group);

}  // namespace mps2d
