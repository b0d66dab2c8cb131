#pragma once
// Body-wall contact: a penalty restraint that keeps a rigid body's outline
// inside its tank and outside the scene's blocks ("a body driven
// against the tank wall"). The seed (Lee, Hwang, Nam & Park) has no contact
// model: its bodies never reach a wall. Without one, a body driven into a
// wall is held back only by the MPS pressure between its particles and the
// wall's, which a fast body outruns: it passes through the wall and the run
// stops on an escaped particle.
//
// The model is the linear spring-dashpot of discrete-element methods
// (Cundall & Strack 1979), on the body's rectangle outline against the
// static solids' faces:
//  - Contact planes: the inner faces of a tank's box (floor, side walls,
//    lid if closed) and the outer faces of a [block.NAME]. A tank's wall
//    particles stand at x0 - (k + 1/2) l0 behind the face x0, a body's outer
//    particles l0/2 inside its outline (rigid_body.hpp), so an outline that
//    stays on the fluid side of the faces keeps every body particle at least
//    l0 from every wall particle.
//  - Points: the outline's four corners against each face (for a flat face
//    a rectangle's deepest point is a corner), and for a block also the
//    block's corners against the body's faces when no body corner is in
//    the block (two rectangles touch vertex to face one way or the other;
//    where two edges cross, a corner of each is in the other and the
//    body's alone count).
//  - Force: along the face normal n, f = max(0, k d - c v_n) at a point of
//    depth d > 0 whose velocity has normal component v_n (> 0 separating).
//    The spring is conservative and the dashpot's power -c v_n^2 is never
//    positive; the clamp f >= 0 (a wall pushes, never pulls) only drops
//    stored spring energy. So a contact can only take energy out.
//  - No tangential friction: the seed models none, a Coulomb law would need
//    a tangential spring with a history (state in every checkpoint), and it
//    does not change whether a body driven against a wall stops there.
// The contact has no state: its load is a function of the rigid state, so
// checkpoints need nothing from it.
//
// Only solids that stand still take part: a tank or block with
// motion = sinusoidal (and the flume's wavemakers) are not contact planes.
#include <string>
#include <vector>

#include "bodies/restraints.hpp"

namespace mps2d::bodies {

/// A static solid as contact sees it: an axis-aligned box.
struct ContactSolid {
  enum class Side { Inside, Outside };
  /// Inside: a tank; the body must stay inside the inner box [lo, hi]. Its
  /// walls are `thickness` thick; `open_top`: no lid (nothing above hi.y).
  /// Outside: a block; the body must stay outside [lo, hi].
  Side side = Side::Inside;
  Vec2 lo{0, 0}, hi{0, 0};  ///< [m]
  double thickness = 0.0;   ///< [m], Inside only
  bool open_top = true;     ///< Inside only
};

struct WallContactSpec {
  std::vector<ContactSolid> solids;
  Vec2 half_size{0, 0};   ///< the body's half width and half height [m]
  double stiffness = 0;   ///< k [N/m per m of depth, per contact point]
  double damping = 0;     ///< c [N s/m per m of depth, per contact point]
};

/// Contact periods of the automatic stiffness, in fluid steps.
constexpr double kContactSteps = 20.0;

/// k = m (2 pi / (kContactSteps dt))^2: one corner's contact lasts half a
/// period of kContactSteps steps of the fluid (10 steps), so a passive
/// solid (restraints once per fluid step) and the explicit integrators
/// (sub-steps <= max_substep) follow it; two corners on a face or the
/// rotation about a corner shorten the period by sqrt(2) or sqrt(3) at most.
double automaticContactStiffness(double mass, double dt);
/// c = 2 zeta sqrt(k m): zeta of the critical damping of mass m on k.
double contactDamping(double zeta, double stiffness, double mass);

class WallContact final : public Restraint {
 public:
  explicit WallContact(WallContactSpec s) : s_(std::move(s)) {}
  Load load(const RigidState& s) const override;
  /// contact_Fx, contact_Fy [N/m]: the contact's force on the body.
  std::vector<std::string> seriesColumns() const override { return {"contact_Fx", "contact_Fy"}; }
  std::vector<std::string> seriesUnits() const override { return {"N/m", "N/m"}; }
  void appendSeries(const RigidState& s, std::vector<double>& row) const override;
  /// Deepest penetration of the outline into any solid at state s (0 when clear) [m].
  double penetration(const RigidState& s) const;
  const WallContactSpec& spec() const { return s_; }

 private:
  WallContactSpec s_;
};

}  // namespace mps2d::bodies
