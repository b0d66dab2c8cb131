#include "sampling.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>

namespace mps2d {

double SurfaceKernel::weight(double r) const {
  const double q = r / h;
  if (q >= 2.0) return 0.0;
  const double a = 1.0 - 0.5 * q;
  return a * a * a * a * (2.0 * q + 1.0);
}

SurfaceKernel surfaceKernel(double l0, double h_over_l0) {
  if (!(l0 > 0.0 && std::isfinite(l0))) throw std::invalid_argument("surfaceKernel: l0 must be positive");
  if (!(h_over_l0 > 0.5 && std::isfinite(h_over_l0)))
    throw std::invalid_argument("surfaceKernel: h must exceed l0 / 2");
  SurfaceKernel k;
  k.l0 = l0;
  k.h = h_over_l0 * l0;
  // Full lattice, evaluated half a spacing between rows (y offset 1/2) and
  // averaged over 16 horizontal offsets in [0, 1): the reference of c = 1.
  const int R = static_cast<int>(std::ceil(2.0 * h_over_l0)) + 2;
  const int M = 16;
  double sum = 0.0;
  for (int m = 0; m < M; ++m) {
    const double ox = (m + 0.5) / M;
    for (int j = -R; j <= R; ++j)
      for (int i = -R; i <= R; ++i) sum += k.weight(l0 * std::hypot(i + ox, j + 0.5));
  }
  k.lattice_sum = sum / M;
  return k;
}

double fluidFraction(const Particles& p, const std::vector<std::size_t>& cand, const SurfaceKernel& k,
                     const Vec2& r) {
  double s = 0.0;
  for (auto j : cand) s += k.weight((p.pos[j] - r).norm());
  return s / k.lattice_sum;
}

std::vector<std::size_t> fluidColumn(const Particles& p, const SurfaceKernel& k, double x) {
  std::vector<std::size_t> c;
  const double w = k.support();
  for (std::size_t j = 0; j < p.size(); ++j)
    if (p.kind[j] == Kind::Fluid && std::abs(p.pos[j].x() - x) < w) c.push_back(j);
  return c;
}

double freeSurfaceLevel(const Particles& p, const SurfaceKernel& k, double x) {
  const auto cand = fluidColumn(p, k, x);
  if (cand.empty()) return std::numeric_limits<double>::quiet_NaN();
  double top = -1e300, bottom = 1e300;
  for (auto j : cand) top = std::max(top, p.pos[j].y()), bottom = std::min(bottom, p.pos[j].y());
  const double step = 0.25 * k.l0;
  auto c = [&](double y) { return fluidFraction(p, cand, k, Vec2(x, y)); };
  // Scan down from where no particle of the column is within reach.
  double hi = top + k.support(), lo = hi;
  bool found = false;
  while (lo > bottom - k.support()) {
    lo = hi - step;
    if (c(lo) >= 0.5) {
      found = true;
      break;
    }
    hi = lo;
  }
  if (!found) return std::numeric_limits<double>::quiet_NaN();  // only spray: no c = 1/2 anywhere
  // c(hi) < 1/2 <= c(lo): bisection.
  while (hi - lo > 1e-4 * k.l0) {
    const double mid = 0.5 * (lo + hi);
    (c(mid) >= 0.5 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

WaveGauge::WaveGauge(std::string name, double x, SurfaceKernel k) : name_(std::move(name)), x_(x), k_(k) {}

void WaveGauge::zeroIfDue(const Particles& p, double t) {
  if (!zero_at_ || zeroed_ || t < *zero_at_) return;
  datum_ = level(p);
  zeroed_ = true;
}

namespace {
// The probe of the header over the fluid particles `each` visits (in
// increasing index, so the sums and the answer do not depend on how the
// candidates were picked).
template <class Visit>
double probeOver(const Particles& p, const SurfaceKernel& k, const Vec2& r, const ProbeSettings& s, Visit each) {
  const double reach = k.support();
  double sw = 0.0, swp = 0.0;
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  each([&](std::size_t j) {
    if (p.kind[j] != Kind::Fluid) return;
    const Vec2 d = p.pos[j] - r;
    if (std::abs(d.x()) >= reach || std::abs(d.y()) >= reach) return;
    const double w = k.weight(d.norm());
    if (w <= 0.0) return;
    sw += w;
    swp += w * p.pressure[j];
    if (s.order >= 1) {
      const Eigen::Vector3d phi(1.0, d.x() / k.l0, d.y() / k.l0);  // scaled: A is O(1)
      A += w * phi * phi.transpose();
      b += w * p.pressure[j] * phi;
    }
  });
  if (sw / k.lattice_sum < s.dry_fraction) return 0.0;
  if (s.order >= 1) {
    // Reciprocal condition estimate from the symmetric eigenvalues; below
    // 1e-6 the linear fit is not determined and the Shepard value is used.
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(A, Eigen::EigenvaluesOnly);
    const auto ev = es.eigenvalues();
    if (ev(0) > 1e-6 * ev(2)) return A.ldlt().solve(b)(0);
  }
  return swp / sw;
}
}  // namespace

double probePressure(const Particles& p, const SurfaceKernel& k, const Vec2& r, const ProbeSettings& s) {
  return probeOver(p, k, r, s, [&](auto&& f) {
    for (std::size_t j = 0; j < p.size(); ++j) f(j);
  });
}

double probePressure(const Particles& p, const std::vector<std::size_t>& candidates, const SurfaceKernel& k,
                     const Vec2& r, const ProbeSettings& s) {
  return probeOver(p, k, r, s, [&](auto&& f) {
    for (std::size_t j : candidates) f(j);
  });
}

PressureProbe::PressureProbe(std::string name, Vec2 r, SurfaceKernel k, ProbeSettings s)
    : name_(std::move(name)), r_(std::move(r)), k_(k), s_(s) {
  if (s_.order != 0 && s_.order != 1)
    throw std::invalid_argument("pressure probe '" + name_ + "': order must be 0 or 1");
}

}  // namespace mps2d
