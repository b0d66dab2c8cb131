#pragma once
// Wave absorber: a damping (sponge) zone at the end of the flume. Fluid
// particles in the zone have their velocity relaxed towards zero,
//   u <- u exp(-sigma(x) dt),                                  (1)
// the exact solution over the step of du/dt = -sigma u, i.e. a linear drag
// body force f = -rho sigma(x) u added to eq 2 and applied, operator-split,
// after the correction (eqs 10-12). To first order (1) is
// u <- u (1 - dt sigma), the damping zone of DualSPHysics (Altomare et al.
// 2017, their damping zone: v = v0 (1 - dt beta ((x - x0)/(x1 - x0))^4),
// beta = 10 1/s by default in DualSPHysics, here sigma_max and p = 4); the
// exponential form cannot overshoot (the factor stays in (0, 1] for any dt).
// The damping coefficient rises smoothly over the zone,
//   sigma(x) = sigma_max s^p,  s = (x - x_start) / (x_end - x_start) in [0, 1]  (2)
// (sigma = 0 before x_start, sigma_max beyond x_end); a smooth rise is what
// keeps the zone's own reflection small (the sponge layers of Israeli &
// Orszag 1981). x_end < x_start is a
// zone rising towards -x (an absorber at the left end).
//
// Momentum: the zone removes momentum only through (1): over a step the
// fluid's momentum per unit depth changes by
//   sum_zone m_i (exp(-sigma_i dt) - 1) u_i,  m_i = rho_i l0^2,
// exactly the impulse of the drag force f integrated over the step, and
// nothing else moves; velocities outside the zone (sigma = 0) are untouched
// to the bit. The drag acts in the frame of the tank, which is at rest in
// the flume; it damps both components, so a standing wave (vertical motion)
// decays in the zone as well as a progressive one. Positions are left to
// the next predictor (eq 8), which moves particles with the damped velocity.
//
// Only free fluid (Kind::Fluid) is damped: walls, dummies and the particles
// of bodies of either model are not.
//
// References
// - Altomare, C., Dominguez, J.M., Crespo, A.J.C., Gonzalez-Cao, J.,
//   Suzuki, T., Gomez-Gesteira, M. & Troch, P. (2017) Long-crested wave
//   generation and absorption for SPH-based DualSPHysics model, Coastal
//   Engineering 127, 37-54 (the damping zone).
// - Israeli, M. & Orszag, S.A. (1981) Approximation of radiation boundary
//   conditions, J. Comput. Phys. 41, 115-135 (sponge layers).
#include <string>

#include "core/forcing.hpp"

namespace mps2d {

struct DampingZoneSettings {
  double x_start = 0.0;      ///< where sigma starts rising from 0 [m]
  double x_end = 1.0;        ///< where sigma reaches sigma_max [m]; != x_start
  double sigma_max = 10.0;   ///< [1/s]
  double exponent = 2.0;     ///< p of (2), >= 1
};

class DampingZone final : public PostCorrectionForcing {
 public:
  /// Throws std::invalid_argument on x_end == x_start, a non-finite bound,
  /// sigma_max < 0 or exponent < 1, naming the value.
  DampingZone(std::string name, DampingZoneSettings s);
  const std::string& name() const override { return name_; }
  void apply(Particles& p, double time_new, double dt) const override;
  /// sigma(x) of (2) [1/s].
  double sigma(double x) const;
  const DampingZoneSettings& settings() const { return s_; }

 private:
  std::string name_;
  DampingZoneSettings s_;
};

/// The default absorber length: one linear wavelength of the design wave
/// (waves::wavelength(period, depth, g)) [m]. A zone shorter than a
/// wavelength either reflects (steep sigma) or lets the wave reach the end
/// wall (weak sigma); one wavelength is the usual minimum in SPH/MPS flumes.
double defaultAbsorberLength(double period, double depth, double g);

}  // namespace mps2d
