#include "collision.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "operators.hpp"

namespace mps2d {

std::size_t collide(Particles& p, const NeighborList& nb, const CollisionSettings& s, double l0, double dt) {
  const std::size_t N = p.size();
  const double dc = s.distance * l0;
  const double dmin = s.overlap * l0;
  std::vector<Vec2> du(N, Vec2::Zero()), dx(N, Vec2::Zero());
  // Pairs are rejected on the squared distance first: almost all of the
  // list lies beyond the collision distance, and the square root is the cost.
  const double reach2 = std::max(dc, dmin) * std::max(dc, dmin);
  std::size_t hits = 0;
#pragma omp parallel for schedule(static) reduction(+ : hits)
  for (std::size_t i = 0; i < N; ++i) {
    if (p.role[i] != Role::Fluid) continue;
    for (std::size_t k = nb.begin(i); k < nb.end(i); ++k) {
      const auto j = nb.index[k];
      if (p.role[j] == Role::Dummy) continue;
      const Vec2 rij = p.pos[j] - p.pos[i];
      const double r2 = rij.squaredNorm();
      if (!(r2 < reach2)) continue;  // r >= dc and r >= dmin: neither pushes
      const double r = std::sqrt(r2);
      const double share = pairShare(p, i, j);
      const Vec2 e = lineOfCentres(p, i, j, rij, r, 1e-9 * l0);
      if (r < dmin) dx[i] -= share * (dmin - r) * e;
      if (r >= dc) continue;
      const double vn = (p.vel[i] - p.vel[j]).dot(e);  // > 0: approaching
      if (vn <= 0.0) continue;
      du[i] -= (1.0 + s.restitution) * share * vn * e;
      ++hits;
    }
  }
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < N; ++i) {
    p.vel[i] += du[i];
    p.pos[i] += dt * du[i] + dx[i];
  }
  return hits;
}

}  // namespace mps2d
