#pragma once
// Pressure force and moment on the hull of an equation-of-motion body
// (seed eqs 16-17, Fig. 7), from the pressures the fluid step left on the
// body's surface particles.
//
// Sign convention. Here n is the OUTWARD unit normal of the body, so the
// fluid pushes along -n:
//   F = -sum P n dS,   M = sum ((x - r_g) x (-P n dS)).k
// The seed's eq 16 carries no minus sign because its n points into the body.
//
// Surface elements. Each particle of the outer ring stands for dS = l0 of
// the face it lies on; a corner particle stands for l0 of each of its two
// faces (the corner split, not the normalised diagonal), so every face has
// exactly its length, nx l0 or ny l0. One HullFace per (particle, face).
//
// Where the pressure is taken. The ring particles sit l0/2 inside the
// faces, so their pressure is the fluid's pressure l0/2 inside the hull; in
// still water that loses rho g W l0/2 of buoyancy (10 % for the seed's barge,
// d = 0.05 m, l0 = 0.01 m), and the body floats l0/2 too deep.
//  - Particle: eq 16 as written, P and x at the particle.
//  - Face:     P carried from the particle to the face centre x = r + n l0/2
//              by the wall condition dP/dn = rho (g.n) (eq 2 at rest; the same
//              extrapolation the core's Neumann dummies use, without the
//              hull's acceleration, whose term is rho a l0/2, under 1 % of
//              the head for the motions here), on wet particles (P > 0),
//              and never below zero. In a hydrostatic field this is exact.
//  - Band:     P at the face centre from the fluid particles within 3 l0 of
//              it: the linear moving-least-squares estimate of the pressure
//              probes (core/sampling.hpp), never below zero. It uses the
//              fluid's pressures over a band about three particles deep
//              instead of one hull particle's (the single
//              particle's pressure carries the particle-to-particle noise
//              of the solve), is exact for any linear pressure field, and
//              reads 0 on a face out of the water.
#include <cstddef>
#include <string>
#include <vector>

#include "bodies/restraints.hpp"
#include "bodies/rigid_body.hpp"
#include "core/particles.hpp"

namespace mps2d::bodies {

enum class HullPressure { Particle, Face, Band };
/// "particle", "face", "band"; throws std::invalid_argument for other names.
HullPressure hullPressureFromName(const std::string& name);
std::vector<std::string> hullPressureNames();

struct HullFace {
  std::size_t k;  ///< particle in the body's reference order
  Vec2 normal;    ///< outward unit normal, body frame; dS = l0
};

/// The faces of the outer ring (corners twice).
std::vector<HullFace> hullFaces(const RigidBody& body);

struct HullPressureSettings {
  HullPressure where = HullPressure::Face;
  double fluid_density = 1000.0;  ///< rho of the wall condition [kg/m^3]
  Vec2 gravity{0.0, -9.81};
};

/// Eqs 16-17 with the current pressures and positions of the body's
/// particles (`idx` in reference order), moment about `centre`; the faces'
/// normals are rotated by `angle`.
Load hullPressureLoad(const Particles& p, const std::vector<std::size_t>& idx, const std::vector<HullFace>& faces,
                      double l0, double angle, const Vec2& centre, const HullPressureSettings& s);

}  // namespace mps2d::bodies
