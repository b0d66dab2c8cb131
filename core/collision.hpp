#pragma once
// Koshizuka's collision model against particle clustering (Koshizuka, Nobe &
// Oka 1998, Int. J. Numer. Meth. Fluids 26, 751): when two particles come
// closer than alpha l0 and approach each other, their relative normal
// velocity is reversed with restitution e, momentum conserved by mass.
#include "neighbors.hpp"
#include "particles.hpp"

namespace mps2d {

struct CollisionSettings {
  bool enabled = true;
  double distance = 0.8;     ///< alpha: collision distance / l0
  double restitution = 0.2;  ///< e
};

/// Applies the velocity changes to fluid-role particles (and moves them by
/// dt times the change). Jacobi style: every change is computed from the
/// same velocities, so the result does not depend on the thread schedule.
/// Returns the number of colliding pairs seen from the fluid side.
std::size_t collide(Particles& p, const NeighborList& nb, const CollisionSettings& s, double l0, double dt);

}  // namespace mps2d
