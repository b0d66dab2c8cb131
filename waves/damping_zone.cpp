#include "damping_zone.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "wave_theory.hpp"

namespace mps2d {

DampingZone::DampingZone(std::string name, DampingZoneSettings s) : name_(std::move(name)), s_(s) {
  auto bad = [&](const char* what, double v) {
    std::ostringstream m;
    m << "damping zone '" << name_ << "': " << what << " = " << v;
    throw std::invalid_argument(m.str());
  };
  if (!std::isfinite(s_.x_start)) bad("x_start is not finite", s_.x_start);
  if (!std::isfinite(s_.x_end)) bad("x_end is not finite", s_.x_end);
  if (s_.x_end == s_.x_start) bad("x_end must differ from x_start; x_end", s_.x_end);
  if (!(std::isfinite(s_.sigma_max) && s_.sigma_max >= 0.0)) bad("sigma_max must be finite and >= 0; sigma_max", s_.sigma_max);
  if (!(std::isfinite(s_.exponent) && s_.exponent >= 1.0)) bad("exponent must be >= 1; exponent", s_.exponent);
}

double DampingZone::sigma(double x) const {
  const double s = (x - s_.x_start) / (s_.x_end - s_.x_start);
  if (s <= 0.0) return 0.0;
  if (s >= 1.0) return s_.sigma_max;
  return s_.sigma_max * std::pow(s, s_.exponent);
}

void DampingZone::apply(Particles& p, double /*time_new*/, double dt) const {
  const std::size_t N = p.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < N; ++i) {
    if (p.kind[i] != Kind::Fluid) continue;
    const double sg = sigma(p.pos[i].x());
    if (sg > 0.0) p.vel[i] *= std::exp(-sg * dt);
  }
}

double defaultAbsorberLength(double period, double depth, double g) { return waves::wavelength(period, depth, g); }

}  // namespace mps2d
