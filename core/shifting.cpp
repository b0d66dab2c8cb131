#include "shifting.hpp"

#include <algorithm>
#include <cmath>

#include "operators.hpp"

namespace mps2d {

double shiftParticles(Particles& p, const NeighborList& nb, const KernelConstants& kc, const ShiftingSettings& s,
                      double dt, std::vector<Vec2>& shift) {
  const std::size_t N = p.size();
  shift.assign(N, Vec2::Zero());
  if (!s.enabled) return 0.0;
  double umax = 0.0;
  for (std::size_t i = 0; i < N; ++i)
    if (p.role[i] == Role::Fluid) umax = std::max(umax, p.vel[i].norm());
  const double alpha = umax * dt;  // Xu et al.'s, for every particle (local_speed: the largest alpha_i)
  if (!(alpha > 0.0)) return 0.0;
  const double re2 = kc.re_n * kc.re_n;
  // Displacements and velocity corrections from the same (unshifted)
  // positions and velocities: the result does not depend on the order.
  std::vector<Vec2> du(N, Vec2::Zero());
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < N; ++i) {
    if (p.kind[i] != Kind::Fluid || p.free_surface[i]) continue;
    Vec2 sum = Vec2::Zero();
    double rsum = 0.0;
    int count = 0;
    bool by_surface = false;
    Eigen::Matrix2d grad = Eigen::Matrix2d::Zero();  // grad(u)_ab = d u_b / d x_a, eq 4 without the minimum
    for (std::size_t k = nb.begin(i); k < nb.end(i); ++k) {
      const auto j = nb.index[k];
      const Vec2 d = p.pos[i] - p.pos[j];  // from j to i
      const double r2 = d.squaredNorm();
      if (!(r2 < re2) || !(r2 > 0.0)) continue;
      const double r = std::sqrt(r2), w = weight(kc.type, r, kc.re_n);
      rsum += r;
      ++count;
      sum += d / (r2 * r);  // (1/r^2) n_ij; rbar^2 is taken out of the sum
      by_surface = by_surface || (p.kind[j] == Kind::Fluid && p.free_surface[j]);
      grad += (-d) * (p.vel[j] - p.vel[i]).transpose() * (w / r2);
    }
    if (count == 0 || (by_surface && !s.surface_band)) continue;
    const double rbar = rsum / count;
    const double alpha_i = s.local_speed ? p.vel[i].norm() * dt : alpha;
    const Vec2 dr = s.coefficient * alpha_i * rbar * rbar * sum;
    shift[i] = dr;
    du[i] = (kDim / kc.n0) * grad.transpose() * dr;  // (dr . grad) u
  }
  double largest = 0.0;
  for (std::size_t i = 0; i < N; ++i) {
    if (p.kind[i] != Kind::Fluid) continue;
    p.pos[i] += shift[i];
    p.vel[i] += du[i];
    largest = std::max(largest, shift[i].norm());
  }
  return largest;
}

}  // namespace mps2d
