#include "piston_wavemaker.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mps2d {

double pistonAcceleration(const waves::PistonMotion& m, double t) {
  const double w = 2.0 * M_PI / m.period;
  const double a = 0.5 * m.stroke, b = m.second_order;
  const double f = a * std::sin(w * t) + b * std::sin(2.0 * w * t);
  const double df = w * (a * std::cos(w * t) + 2.0 * b * std::cos(2.0 * w * t));
  const double ddf = -w * w * (a * std::sin(w * t) + 4.0 * b * std::sin(2.0 * w * t));
  const double D = m.ramp_time;
  double ddr = 0.0;
  if (D > 0.0 && t > 0.0 && t < D) ddr = 0.5 * (M_PI / D) * (M_PI / D) * std::cos(M_PI * t / D);
  return ddr * f + 2.0 * waves::rampRate(t, D) * df + waves::rampFactor(t, D) * ddf;
}

PistonWavemaker::PistonWavemaker(std::string name, std::vector<std::size_t> indices, std::vector<Vec2> reference,
                                 waves::PistonMotion motion)
    : name_(std::move(name)), idx_(std::move(indices)), ref_(std::move(reference)), m_(motion) {
  if (idx_.size() != ref_.size())
    throw std::invalid_argument("PistonWavemaker '" + name_ + "': indices and reference positions differ in size");
  if (!(m_.period > 0.0 && std::isfinite(m_.period)))
    throw std::invalid_argument("PistonWavemaker '" + name_ + "': the period must be finite and positive");
}

double PistonWavemaker::maxSpeed() const { return waves::pistonMaxSpeed(m_); }

void PistonWavemaker::apply(Particles& p, double t) const {
  const Vec2 dx(displacement(t), 0.0), v(velocity(t), 0.0), a(acceleration(t), 0.0);
  for (std::size_t k = 0; k < idx_.size(); ++k) {
    p.pos[idx_[k]] = ref_[k] + dx;
    p.vel[idx_[k]] = v;
    p.acc[idx_[k]] = a;
  }
}

std::unique_ptr<PistonWavemaker> addPistonWavemaker(Particles& p, const std::string& name,
                                                    const PistonGeometry& g, const waves::PistonMotion& motion,
                                                    double l0, double rho, std::int32_t group) {
  const long nx = std::lround(g.width / l0), ny = std::lround(g.height / l0);
  if (nx <= 0 || ny <= 0)
    throw std::invalid_argument("wavemaker '" + name + "': the paddle " + std::to_string(g.width) + " m x " +
                                std::to_string(g.height) + " m holds no particle at l0 = " + std::to_string(l0) +
                                " m");
  std::vector<std::size_t> idx;
  std::vector<std::size_t> walls;
  for (long j = 0; j < ny; ++j)
    for (long i = 0; i < nx; ++i) {
      const bool wall = nx - 1 - i < g.wall_layers;  // the wetted face, at +x, only
      // Rows at y + j l0: the bottom row lies on the paddle's bottom edge (see
      // PistonGeometry: no gap under the paddle).
      const Vec2 x(g.x + (double(i) + 0.5) * l0, g.y + double(j) * l0);
      idx.push_back(p.add(wall ? Kind::Wall : Kind::Dummy, wall ? Role::Boundary : Role::Dummy, x, Vec2::Zero(),
                          rho, group));
      if (wall) walls.push_back(idx.back());
    }
  // Each dummy stands behind the face particle of its row (the nearest wall
  // particle; first of equals: deterministic), so it is dry exactly when
  // that face particle is above the water (DummyPressure). No dummy stands
  // behind the dry back or the bottom: a dry dummy within reach of the
  // wetted face would be a pressure sink (P = 0) that draws fluid through
  // the face (measured: with a wall layer all round, as a [block] has,
  // fluid leaked into a 4-l0 paddle within 2 s).
  for (auto i : idx) {
    if (p.role[i] != Role::Dummy || walls.empty()) continue;
    std::size_t best = walls.front();
    double bd = 1e300;
    for (auto w : walls) {
      const double dd = (p.pos[w] - p.pos[i]).squaredNorm();
      if (dd < bd - 1e-12 * bd) bd = dd, best = w;
    }
    p.boundary_of[i] = static_cast<std::int64_t>(best);
  }
  std::vector<Vec2> ref;
  ref.reserve(idx.size());
  for (auto i : idx) ref.push_back(p.pos[i]);
  return std::make_unique<PistonWavemaker>(name, std::move(idx), std::move(ref), motion);
}

}  // namespace mps2d
