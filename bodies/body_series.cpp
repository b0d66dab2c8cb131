#include "bodies/body_series.hpp"

namespace mps2d::bodies {

std::vector<std::string> rigidSeriesColumns(const Restraints& restraints, bool hinged) {
  std::vector<std::string> c{"x", "y", "theta", "vx", "vy", "omega", "Fx", "Fy", "Mz"};
  if (!restraints.empty()) c.insert(c.end(), {"Rx", "Ry", "Rz"});
  if (hinged) c.insert(c.end(), {"hinge_Fx", "hinge_Fy"});
  for (auto& k : restraints.seriesColumns()) c.push_back(std::move(k));
  return c;
}

void appendRigidSeries(std::vector<double>& row, const RigidState& s, const Load& hydro, const Restraints& restraints,
                       const std::optional<Vec2>& hinge_reaction) {
  row.insert(row.end(), {s.centre.x(), s.centre.y(), s.angle, s.velocity.x(), s.velocity.y(), s.angular_velocity,
                         hydro.force.x(), hydro.force.y(), hydro.moment});
  if (!restraints.empty()) {
    const Load r = restraints.load(s);
    row.insert(row.end(), {r.force.x(), r.force.y(), r.moment});
  }
  if (hinge_reaction) row.insert(row.end(), {hinge_reaction->x(), hinge_reaction->y()});
  restraints.appendSeries(s, row);
}

}  // namespace mps2d::bodies
