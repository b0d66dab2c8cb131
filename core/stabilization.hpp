#pragma once
// The corrected pressure gradient and dynamic stabilisation, the pair the
// improved-MPS literature uses in place of Koshizuka's minimum-pressure
// gradient and collision model (the list of schemes).
//
// Corrected gradient (Khayyer & Gotoh 2011, J. Comput. Phys. 230, 3093,
// their eq 23, after Randles & Libersky 1996): eq 4 with P_i in place of
// P_min and the dimension factor d replaced by the inverse of the
// neighbourhood's moment matrix,
//
//   <grad P>_i = C_i (1/n0) sum_j (P_j - P_i)/r_ij^2 r_ij w_ij,
//   C_i = [ (1/n0) sum_j w_ij r_ij r_ij^T / r_ij^2 ]^-1,
//
// which is exact for a linear pressure field whatever the arrangement of the
// neighbours (eq 4 is exact only for a full, regular one: C_i = d I then).
// It is not repulsive: P_j - P_i takes both signs, so nothing in it stops
// two particles from closing in, which is why the correction alone made
// still water unstable.
//
// Dynamic stabilisation after Tsuruta, Khayyer & Gotoh (2013), Comput.
// Fluids 82, 158: a pair closer than d_DS gets the momentum-conserving
// relative normal velocity that brings it back to d_DS in one step, shared
// by mass (a wall or hull partner does not move), and nothing otherwise.
// Here it is applied after the corrector, as a velocity change (which is
// what their pressure-like pair term does to the velocity) with positions
// moved by dt times it, the corrector's convention (eq 12).
#include <vector>

#include "kernel.hpp"
#include "neighbors.hpp"
#include "operators.hpp"
#include "particles.hpp"

namespace mps2d {

enum class GradientForm {
  Minimum,    ///< eq 4 with P_min (Koshizuka et al.), the seed's
  Corrected,  ///< Khayyer & Gotoh (2011), above
};
GradientForm gradientFormFromName(const std::string& name);  ///< throws std::invalid_argument
const char* gradientFormName(GradientForm g);
std::vector<std::string> gradientFormNames();

/// The corrected gradient of the header on particles of role `only`, over
/// neighbours within re_n that carry pressure (dummies as `dummies` says),
/// plus `minimum_weight` times the part the minimum form of eq 4 adds to
/// the plain one, (d/n0) (P_i - P_min) sum_j r_ij w_ij / r_ij^2: a
/// repulsion of each particle from the side where its neighbours crowd,
/// as strong as the pressure varies around it. Weight 0 is the corrected
/// gradient alone; 1 adds the whole of Koshizuka's stabilisation to it.
/// Reads the list's stored distances, as pressureGradient does. Where the
/// moment matrix is nearly singular (det below a quarter of (trace/2)^2: a
/// neighbourhood drawn out along a line, a splash) C_i falls back to the
/// isotropic (d n0/n_i) I that a full neighbourhood gives.
void correctedPressureGradient(const Particles& p, const NeighborList& nb, const KernelConstants& kc, Role only,
                               const DummyPressure& dummies, double minimum_weight, std::vector<Vec2>& grad);

/// Dynamic stabilisation: for fluid-role particles i and every non-dummy
/// neighbour j closer than `distance` (m) at the current positions, the
/// relative normal velocity (u_j - u_i).e_ij is raised to (distance - r)/dt
/// when it is below that. Jacobi style (every change from the same
/// velocities), so the thread schedule does not change the result. Returns
/// the number of pairs changed, seen from the fluid side.
std::size_t dynamicStabilization(Particles& p, const NeighborList& nb, double distance, double dt);

}  // namespace mps2d
