#include "stabilization.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace mps2d {

GradientForm gradientFormFromName(const std::string& name) {
  if (name == "minimum") return GradientForm::Minimum;
  if (name == "corrected") return GradientForm::Corrected;
  throw std::invalid_argument("unknown gradient form '" + name + "' (minimum, corrected)");
}

const char* gradientFormName(GradientForm g) { return g == GradientForm::Minimum ? "minimum" : "corrected"; }

std::vector<std::string> gradientFormNames() { return {"minimum", "corrected"}; }

void correctedPressureGradient(const Particles& p, const NeighborList& nb, const KernelConstants& kc, Role only,
                               const DummyPressure& dummies, double minimum_weight, std::vector<Vec2>& grad) {
  nb.requireDistances("correctedPressureGradient");
  const std::size_t N = p.size();
  grad.assign(N, Vec2::Zero());
  const double re = kc.re_n;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < N; ++i) {
    if (p.role[i] != only) continue;
    double mxx = 0.0, mxy = 0.0, myy = 0.0, n = 0.0, pmin = p.pressure[i];
    Vec2 g = Vec2::Zero(), crowd = Vec2::Zero();  // crowd: sum w e / r
    for (std::size_t k = nb.begin(i); k < nb.end(i); ++k) {
      const double r = nb.dist[k];
      if (!(r < re) || r <= 0.0) continue;
      const auto j = nb.index[k];
      double pj;
      if (!dummies.gradientPressure(p, i, j, pj)) continue;
      const double w = weight(kc.type, r, re);
      if (w <= 0.0) continue;
      const Vec2 e = (p.pos[j] - p.pos[i]) / r;
      mxx += w * e.x() * e.x();
      mxy += w * e.x() * e.y();
      myy += w * e.y() * e.y();
      n += w;
      g += (pj - p.pressure[i]) / r * w * e;
      crowd += w / r * e;
      pmin = std::min(pmin, pj);
    }
    if (n <= 0.0) continue;
    // M = (1/n0) sum w e e^T; the 1/n0 of M and of the sum cancel in C_i g.
    const double det = mxx * myy - mxy * mxy;
    const double half_trace = 0.5 * (mxx + myy);
    if (det > 0.25 * half_trace * half_trace) {
      grad[i] = Vec2(myy * g.x() - mxy * g.y(), -mxy * g.x() + mxx * g.y()) / det;
    } else {
      grad[i] = (kDim / n) * g;  // C_i = (d n0/n) I: the isotropic neighbourhood's
    }
    if (minimum_weight > 0.0) grad[i] += minimum_weight * (kDim / kc.n0) * (p.pressure[i] - pmin) * crowd;
  }
}

std::size_t dynamicStabilization(Particles& p, const NeighborList& nb, double distance, double dt) {
  const std::size_t N = p.size();
  std::vector<Vec2> du(N, Vec2::Zero());
  const double d2 = distance * distance;
  std::size_t hits = 0;
#pragma omp parallel for schedule(static) reduction(+ : hits)
  for (std::size_t i = 0; i < N; ++i) {
    if (p.role[i] != Role::Fluid) continue;
    for (std::size_t k = nb.begin(i); k < nb.end(i); ++k) {
      const auto j = nb.index[k];
      if (p.role[j] == Role::Dummy) continue;
      const Vec2 rij = p.pos[j] - p.pos[i];
      const double r2 = rij.squaredNorm();
      if (!(r2 < d2)) continue;
      const double r = std::sqrt(r2);
      const Vec2 e = lineOfCentres(p, i, j, rij, r, 1e-9 * distance);
      const double separating = (p.vel[j] - p.vel[i]).dot(e);
      const double needed = (distance - r) / dt;
      if (separating >= needed) continue;
      du[i] -= pairShare(p, i, j) * (needed - separating) * e;
      ++hits;
    }
  }
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < N; ++i) {
    p.vel[i] += du[i];
    p.pos[i] += dt * du[i];
  }
  return hits;
}

}  // namespace mps2d
