#pragma once
// Small particle sets the operator tests share: a neighbour list built in
// one call, and a pair of particles (a fluid particle and a fluid, wall or
// dummy partner) with its list.
#include "core/neighbors.hpp"
#include "core/particles.hpp"

namespace mps2d::testing {

inline NeighborList neighbours(const Particles& p, double radius) {
  CellGrid g;
  NeighborList nb;
  findNeighbors(p.pos, radius, g, nb);
  return nb;
}

struct Pair {
  Particles p;
  NeighborList nb;
};

/// A fluid particle at xi and a partner at xj of role role_j (Boundary: a
/// wall particle, Dummy: a dummy), with the neighbour list of radius
/// `radius`. An indexed partner comes first, as Particles requires, so the
/// fluid particle is index 1 then; two fluid particles keep the order i, j.
inline Pair pair(const Vec2& xi, const Vec2& vi, double rho_i, const Vec2& xj, const Vec2& vj, double rho_j,
                 Role role_j, double radius) {
  Pair q;
  if (role_j != Role::Fluid) {
    q.p.add(role_j == Role::Boundary ? Kind::Wall : Kind::Dummy, role_j, xj, vj, rho_j, 0);
    q.p.add(Kind::Fluid, Role::Fluid, xi, vi, rho_i, -1);
  } else {
    q.p.add(Kind::Fluid, Role::Fluid, xi, vi, rho_i, -1);
    q.p.add(Kind::Fluid, Role::Fluid, xj, vj, rho_j, -1);
  }
  q.nb = neighbours(q.p, radius);
  return q;
}

}  // namespace mps2d::testing
