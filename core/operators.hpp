#pragma once
// MPS particle-interaction models as free functions over structure-of-arrays
// data (seed sections 2.2-2.4). The loops (and their threading) live in
// operators.cpp; the per-pair algebra is in these inline helpers.
//
// numberDensity, markFreeSurface, pressureGradient and velocityDivergence
// (and the pressure equation's assembly) read the pair distances the list
// stored when it was built (NeighborList::dist): call them at the positions
// of the last findNeighbors, as the step does. The others (gradient,
// laplacian, velocityLaplacian) recompute distances from p.pos.
#include <algorithm>
#include <string>
#include <vector>

#include "kernel.hpp"
#include "neighbors.hpp"
#include "particles.hpp"

namespace mps2d {

constexpr int kDim = 2;  ///< d of eqs 4 and 6

/// True for particles whose pressure enters eq 9 and the gradient of eq 4.
inline bool carriesPressure(Role r) { return r != Role::Dummy; }

/// How dummy particles (Fig. 6) enter the pressure equation and gradient.
///  - None:    Koshizuka's original: dummies count in eq 5 only, so the
///             Laplacian and gradient stencils of particles near a wall are
///             cut short, which acts as a zero normal pressure gradient.
///  - Neumann: a dummy j seen from particle i carries
///             P_j = P_i + rho_i (g - a_j).(r_j - r_i), the wall condition
///             dP/dn = rho (g - a).n of eq 2 at a wall accelerating with a_j
///             (for still water: the hydrostatic extrapolation). It keeps eq 9
///             symmetric (the term is known) and makes the hydrostatic state
///             an exact solution next to walls, which the cut stencils are not.
///             A dummy behind a wall particle that is on the free surface
///             (above the water line) is dry: P_j = 0, like the surface.
///             With clip_negative (solver.clip_negative_dummy_pressure) the
///             gradient (eq 4) sees a wet dummy's pressure clipped like the
///             solved ones, P_j = max(0, P_i + rho_i (g - a_j).(r_j - r_i)):
///             a dummy above the water line behind a wet wall particle,
///             seen from a particle below it, extrapolates to P_j < 0 and
///             lowers that particle's minimum pressure. Eq 9 keeps the
///             linear extrapolation: the clip depends on the unknown P_i
///             there, and taking the previous step's P_i instead (the
///             linearisation that keeps the matrix as it is) broke the first
///             step from rest (every P_i = 0: each dummy above its fluid
///             particle read as dry, a hydrostatic error of 5 rho g l0,
///             test_pressure HydrostaticFirstStepFromRest).
struct DummyPressure {
  bool neumann = true;
  Vec2 gravity{0.0, -9.81};
  bool clip_negative = false;
  double surface_head = 0.0;  ///< the free surface's Dirichlet pressure over density (PressureSettings) [m^2/s^2]
  bool dry(const Particles& p, std::size_t j) const {
    const auto b = p.boundary_of[j];
    return b >= 0 && p.free_surface[static_cast<std::size_t>(b)];
  }
  /// A dry dummy's pressure: that of the surface particle it stands behind.
  double surfacePressure(const Particles& p, std::size_t j) const {
    return surface_head * p.density[static_cast<std::size_t>(p.boundary_of[j])];
  }
  /// P_j - P_i for a wet dummy j (eq 9's known term; not clipped).
  double differenceFrom(const Particles& p, std::size_t i, std::size_t j) const {
    return p.density[i] * (gravity - p.acc[j]).dot(p.pos[j] - p.pos[i]);
  }
  /// P_j as particle i sees it (the gradient, eq 4).
  double pressureOf(const Particles& p, std::size_t i, std::size_t j) const {
    if (dry(p, j)) return surfacePressure(p, j);  // as on the free surface
    const double v = p.pressure[i] + differenceFrom(p, i, j);
    return clip_negative ? std::max(0.0, v) : v;
  }
  /// The pressure of any neighbour j in i's gradient: its own if it carries
  /// pressure, a dummy's by the rule above; false for a dummy without the
  /// Neumann rule, which does not enter.
  bool gradientPressure(const Particles& p, std::size_t i, std::size_t j, double& pj) const {
    if (carriesPressure(p.role[j])) {
      pj = p.pressure[j];
      return true;
    }
    if (!neumann) return false;
    pj = pressureOf(p, i, j);
    return true;
  }
};

/// The part of a pair's momentum exchange that fluid-role particle i takes,
/// m_j / (m_i + m_j) (equal volumes: by density); a kinematic partner (wall,
/// hull) has infinite mass and i takes all of it. Collisions and the
/// dynamic stabilisation share it.
inline double pairShare(const Particles& p, std::size_t i, std::size_t j) {
  return p.role[j] == Role::Fluid ? p.density[j] / (p.density[i] + p.density[j]) : 1.0;
}

/// The unit vector from i to j, r_ij = r_j - r_i at distance r. Coincident
/// particles (r <= tiny) have no line of centres: they part along x, the
/// lower id to the left, the same choice seen from either side.
inline Vec2 lineOfCentres(const Particles& p, std::size_t i, std::size_t j, const Vec2& rij, double r, double tiny) {
  return r > tiny ? Vec2(rij / r) : Vec2(p.id[i] < p.id[j] ? 1.0 : -1.0, 0.0);
}

/// Eq 5: n_i = sum_j w(|r_j - r_i|) with radius re_n, over all particles.
void numberDensity(const Particles& p, const NeighborList& nb, const KernelConstants& kc,
                   std::vector<double>& n);

/// Eq 13: flags particles that carry pressure with n_i < beta n0. With
/// count_ratio > 0 a particle must also have fewer than count_ratio N0
/// neighbours within re_n (N0 of the full lattice), the auxiliary criterion
/// of Lee, Park, Kim, Jeong & Hwang (2011, Comput. Methods Appl. Mech. Engrg.
/// 200, 1113): in a disordered interior n dips below beta n0 while the
/// neighbour count stays near N0, and a false surface particle (P = 0 inside
/// the fluid) is a hole that collapses and feeds noise into the flow.
///
/// With asymmetry > 0 a particle below beta n0 must also have its
/// neighbours on one side: |sum_j (r_j - r_i) w_ij| / n0 > asymmetry l0
/// (the kernel-weighted offset of their centroid). A particle inside the
/// fluid with a thinned but balanced neighbourhood is not a surface one:
/// the nearly-symmetric-arrangement test of Khayyer, Gotoh & Shao (2009,
/// "Enhanced predictions of wave impact pressure by improved incompressible
/// SPH methods", Appl. Ocean Res. 31, 111), on eq 5's kernel.
///
/// The centroid test alone can leave a connected piece of water with no
/// surface particle (a droplet or a jet whose particles all have balanced
/// neighbourhoods): its block of eq 9 is then singular and CG fails. So with
/// asymmetry > 0 every such piece is anchored (anchorClusters).
void markFreeSurface(Particles& p, const NeighborList& nb, const KernelConstants& kc, double beta,
                     double count_ratio, double asymmetry = 0.0);

/// Every connected set of pressure-carrying particles (connected by pairs
/// closer than `radius`, the reach of eq 9's matrix: re_lap) with no
/// free-surface particle gets its member of least number density flagged
/// (the lowest index among equals), so eq 9 has a Dirichlet condition in
/// every block and a unique solution. Dry dummies (P = 0 in eq 9) are not
/// counted: a piece held only by them gets a flag it did not need, which
/// costs accuracy at one particle, never solvability.
void anchorClusters(Particles& p, const NeighborList& nb, double radius);

/// Eq 4 in the stable form of Koshizuka et al.: phi_i is replaced by the
/// minimum of phi over i and its neighbours within re_n, so the pairwise
/// contributions are all repulsive. Evaluated for i with role `only`,
/// neighbours j that carry pressure; other entries of `grad` are zero.


/// Dummies enter as `dummies` says.
///
/// own_density_on_surface (solver.surface_gradient = own_density): on
/// free-surface particles (eq 13) the sum is divided by their own number
/// density, d/max(n_i, n0/2), instead of d/n0 (a Shepard-type
/// normalisation). Their neighbours lie on one side, so eq 4 over n0 falls
/// short: on a flat lattice's top row it gives exactly half of a linear
/// field's normal gradient, and the rows below must carry extra pressure
/// to hold that row up. There n_i = 0.62 n0, so this restores 0.81 of
/// the gradient; in settled water, where the surface particles have n_i of
/// 0.65-0.92 n0 (median 0.79), it brings the interior pressure to within
/// 0.05 rho g l0 of hydrostatic (docs/pressure.md, with
/// solver.free_surface_pressure = solved; the inverse moment matrix, exact
/// on the flat lattice, measured 0.2 rho g l0 low). The floor n0/2: a
/// splash or a corner particle is not pushed harder than twice eq 4.
void pressureGradient(const Particles& p, const NeighborList& nb, const KernelConstants& kc, Role only,
                      const DummyPressure& dummies, std::vector<Vec2>& grad, bool own_density_on_surface = false);

/// Plain eq 4 of an arbitrary scalar field on every particle (tests, diagnostics).
void gradient(const Particles& p, const NeighborList& nb, const KernelConstants& kc,
              const std::vector<double>& phi, std::vector<Vec2>& grad);

/// Eq 6 of a scalar field with radius re_lap, on every particle, neighbours
/// that carry pressure.
void laplacian(const Particles& p, const NeighborList& nb, const KernelConstants& kc,
               const std::vector<double>& phi, std::vector<double>& lap);

/// Eq 6 of the velocity on fluid-role particles (viscous term of eq 2).
void velocityLaplacian(const Particles& p, const NeighborList& nb, const KernelConstants& kc,
                       std::vector<Vec2>& lap);

/// MPS divergence (d/n0) sum (u_j - u_i).(r_j - r_i)/r^2 w, radius re_n, on
/// particles that carry pressure (used by the mixed source term) and over
/// every neighbour. `solid_shift` is added to the velocity of kinematic
/// (non-fluid) neighbours: under the Neumann wall condition the wall's push
/// on the fluid (dP/dn = rho (g - a).n) is already in the dummies, so a
/// solid is seen as if the predictor had accelerated it like the fluid,
/// u_j + dt (g - a_j), and still water gives a zero source instead of
/// counting the wall's support twice.
void velocityDivergence(const Particles& p, const NeighborList& nb, const KernelConstants& kc,
                        const Vec2& gravity_dt, double dt_for_acc, std::vector<double>& div);

/// Rate of change of the number density (eq 5) that the velocities would
/// give, Dn_i/Dt = sum_j w'(r_ij) (u_j - u_i).(r_j - r_i)/r_ij, radius re_n,
/// on particles that carry pressure: the time derivative of eq 5 taken
/// exactly, which Khayyer & Gotoh (2009) put in place of (n* - n0)/dt in
/// eq 9 (their "higher-order source"; for the Koshizuka kernel
/// w' = -re/r^2, their sum of re/r^3). Kinematic neighbours are shifted as
/// in velocityDivergence.
void numberDensityRate(const Particles& p, const NeighborList& nb, const KernelConstants& kc,
                       const Vec2& gravity_dt, double dt_for_acc, std::vector<double>& rate);

}  // namespace mps2d
