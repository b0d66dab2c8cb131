#pragma once
// Particle shifting against the disorder of a Lagrangian particle cloud
// (Xu, Stansby & Laurence 2009, "Accuracy and stability in incompressible
// SPH (ISPH) based on the projection method and a new approach", J. Comput.
// Phys. 228, 6703, eqs 19-21; the same displacement is used in MPS). After
// the corrector each fluid particle is moved by
//
//    dr_i = C alpha sum_j (rbar_i / r_ij)^2 n_ij,   n_ij = (r_i - r_j)/r_ij,
//
// over its neighbours within re_n (every role: walls and hulls push too),
// alpha = u_max dt (the largest fluid speed of the step; or the particle's
// own |u_i| dt with local_speed), rbar_i the mean
// distance to those neighbours, C a small coefficient (Xu et al.: 0.01-0.1,
// 0.04 in their runs). The particle's velocity follows by the first-order
// Taylor step u_i += (dr_i . grad) u_i (their eq 21; the pressure needs none,
// MPS solves it anew each step).
//
// A free-surface particle (eq 13) has no neighbours outside the fluid, so
// the sum pushes it out of the water; it is not shifted at all. The layer
// below it (fluid particles with a free-surface neighbour within re_n) misses
// part of its neighbours too, so there the sum points up, toward the
// surface, and step after step lifts that layer into the unshifted surface
// row, raising the water's level and the pressure beneath (the dam break's
// wall pressure after the impact, docs/pressure.md).
// `surface_band = false` leaves that layer unshifted as well. (Keeping
// only the part along the surface, as Lind, Xu, Stansby & Rogers 2012,
// J. Comput. Phys. 231, 1499, do with a normal from the concentration
// gradient, leaves nothing of this sum: its direction is that normal. With
// the normal of the kernel-weighted neighbours instead, the projected shift
// of a jittered flat surface still points 8 % into the water on average:
// tests/test_operators.cpp.)
// The shift is a correction of the cloud, not of the flow: it moves
// particles by a fraction C of u_max dt at most of the order of the
// imbalance, nothing in still water at rest.
#include <string>
#include <vector>

#include "kernel.hpp"
#include "neighbors.hpp"
#include "particles.hpp"

namespace mps2d {

struct ShiftingSettings {
  bool enabled = false;
  double coefficient = 0.04;  ///< C of Xu et al. (2009) [-]
  bool surface_band = true;   ///< shift the particles with a free-surface neighbour
  /// alpha_i = |u_i| dt, the particle's own speed (Lind, Xu, Stansby & Rogers
  /// 2012: their diffusion coefficient D = A h |u_i| dt), instead of Xu's u_max dt for all: water
  /// at rest beside a fast jet is then left alone.
  bool local_speed = false;
};

/// Moves the Kind::Fluid particles off the free surface (not passively
/// moving solids, whose particles keep their rigid arrangement) by dr_i of the header and
/// corrects their velocities; positions are read from p.pos (the list's
/// stored distances are not used: the corrector has moved the particles
/// since the search). `shift` receives dr_i (zero for the others). Returns
/// the largest |dr_i| [m].
double shiftParticles(Particles& p, const NeighborList& nb, const KernelConstants& kc, const ShiftingSettings& s,
                      double dt, std::vector<Vec2>& shift);

}  // namespace mps2d
