#include "bodies/wall_contact.hpp"

#include <algorithm>
#include <cmath>

#include "bodies/rigid_body.hpp"
#include "bodies/rigid_math.hpp"

namespace mps2d::bodies {

double automaticContactStiffness(double mass, double dt) {
  const double w = 2.0 * kPi / (kContactSteps * dt);
  return mass * w * w;
}

double contactDamping(double zeta, double stiffness, double mass) { return 2.0 * zeta * std::sqrt(stiffness * mass); }

namespace {

/// Calls emit(point, n, depth) for every contact point at state s: `point`
/// (world) is `depth` > 0 deep, n the unit normal the solid pushes the body
/// along.
template <class Emit>
void forEachContact(const WallContactSpec& spec, const RigidState& s, Emit&& emit) {
  const Vec2 h = spec.half_size;
  Vec2 corner[4];
  int n = 0;
  for (double sx : {-1.0, 1.0})
    for (double sy : {-1.0, 1.0}) corner[n++] = s.centre + rotate(Vec2(sx * h.x(), sy * h.y()), s.angle);
  for (const auto& so : spec.solids) {
    if (so.side == ContactSolid::Side::Inside) {
      // The wall region around the inner box; a corner beyond it has left
      // the tank altogether and meets no wall.
      const double t = so.thickness, top = so.open_top ? so.hi.y() : so.hi.y() + t;
      for (const Vec2& c : corner) {
        if (c.x() < so.lo.x() - t || c.x() > so.hi.x() + t || c.y() < so.lo.y() - t || c.y() > top) continue;
        if (c.x() < so.lo.x()) emit(c, Vec2(1, 0), so.lo.x() - c.x());
        if (c.x() > so.hi.x()) emit(c, Vec2(-1, 0), c.x() - so.hi.x());
        if (c.y() < so.lo.y()) emit(c, Vec2(0, 1), so.lo.y() - c.y());
        if (!so.open_top && c.y() > so.hi.y()) emit(c, Vec2(0, -1), c.y() - so.hi.y());
      }
    } else {
      // Body corners inside the block: out through the nearest face.
      bool corner_in = false;
      for (const Vec2& c : corner) {
        if (!(c.x() > so.lo.x() && c.x() < so.hi.x() && c.y() > so.lo.y() && c.y() < so.hi.y())) continue;
        const double d[4] = {c.x() - so.lo.x(), so.hi.x() - c.x(), c.y() - so.lo.y(), so.hi.y() - c.y()};
        const Vec2 nn[4] = {Vec2(-1, 0), Vec2(1, 0), Vec2(0, -1), Vec2(0, 1)};
        const int k = static_cast<int>(std::min_element(d, d + 4) - d);
        emit(c, nn[k], d[k]);
        corner_in = true;
      }
      // Block corners inside the body (the body lying across a narrower
      // block): the body moves off them, along the inward normal of its
      // nearest face. Only when no body corner is in the block: where two
      // edges cross, a corner of each lies in the other, and both would
      // count the one overlap twice.
      if (corner_in) continue;
      const Vec2 bc[4] = {so.lo, Vec2(so.hi.x(), so.lo.y()), Vec2(so.lo.x(), so.hi.y()), so.hi};
      for (const Vec2& p : bc) {
        const Vec2 q = rotate(p - s.centre, -s.angle);
        if (!(std::abs(q.x()) < h.x() && std::abs(q.y()) < h.y())) continue;
        const double dx = h.x() - std::abs(q.x()), dy = h.y() - std::abs(q.y());
        const Vec2 m = dx <= dy ? Vec2(q.x() < 0 ? -1.0 : 1.0, 0.0) : Vec2(0.0, q.y() < 0 ? -1.0 : 1.0);
        emit(p, Vec2(-rotate(m, s.angle)), std::min(dx, dy));
      }
    }
  }
}

}  // namespace

Load WallContact::load(const RigidState& s) const {
  Load l;
  forEachContact(s_, s, [&](const Vec2& p, const Vec2& n, double depth) {
    const double vn = RigidBody::velocityAt(s, p).dot(n);  // > 0: separating
    const double f = std::max(0.0, s_.stiffness * depth - s_.damping * vn);
    const Vec2 F = f * n;
    l.force += F;
    l.moment += cross(p - s.centre, F);
  });
  return l;
}

double WallContact::penetration(const RigidState& s) const {
  double worst = 0.0;
  forEachContact(s_, s, [&](const Vec2&, const Vec2&, double depth) { worst = std::max(worst, depth); });
  return worst;
}

void WallContact::appendSeries(const RigidState& s, std::vector<double>& row) const {
  const Load l = load(s);
  row.insert(row.end(), {l.force.x(), l.force.y()});
}

}  // namespace mps2d::bodies
