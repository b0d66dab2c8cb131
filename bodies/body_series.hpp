#pragma once
// The time-series columns both body models write, so runs of the two can be
// compared column by column: state, hydrodynamic load (pressure and
// viscous, without gravity and restraints, per unit depth, moment about
// the centre), for a restrained body the restraint load, for a hinged body
// the hinge's reaction force, and each restraint's own columns (a mooring
// line's tension).
#include <optional>
#include <string>
#include <vector>

#include "bodies/restraints.hpp"
#include "bodies/rigid_body.hpp"
#include "core/floating_body.hpp"

namespace mps2d::bodies {

/// x y theta vx vy omega Fx Fy Mz [Rx Ry Rz] [hinge_Fx hinge_Fy] [mooring1_T ...] [contact_Fx contact_Fy]:
/// [m] [rad] [m/s] [rad/s] [N/m] [N m/m] [N/m] [N/m] [N/m]. Rx Ry Rz are the
/// declared restraints' load (springs, lines, dampers), written when there
/// is one; the wall contact's force has its own columns.
std::vector<std::string> rigidSeriesColumns(const Restraints& restraints, bool hinged);
/// The units of rigidSeriesColumns, in its order.
std::vector<std::string> rigidSeriesUnits(const Restraints& restraints, bool hinged);

/// Geometry and mass properties of the rigid rectangle (per unit depth):
/// width, height [m], initial_x, initial_y [m], initial_angle [rad],
/// density [kg/m^3], mass [kg/m], inertia (I_zz about the centroid) [kg m^2/m],
/// lattice_inertia [kg m^2/m], particles (count) [1]; with a body-wall
/// contact in `restraints`, contact_stiffness [N/m^2] and contact_damping
/// [N s/m^2] (per contact point, per unit depth) as used.
std::vector<Quantity> rigidProperties(const RigidBody& b, const Restraints* restraints = nullptr);

/// The restraint columns (their load and own columns at state s) are
/// written when `restraints` is not empty, the hinge columns when
/// `hinge_reaction` holds a value: as rigidSeriesColumns(restraints, hinged).
void appendRigidSeries(std::vector<double>& row, const RigidState& s, const Load& hydro, const Restraints& restraints,
                       const std::optional<Vec2>& hinge_reaction);

}  // namespace mps2d::bodies
