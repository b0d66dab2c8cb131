#include "bodies/body_series.hpp"

#include "bodies/wall_contact.hpp"

namespace mps2d::bodies {

std::vector<std::string> rigidSeriesColumns(const Restraints& restraints, bool hinged) {
  std::vector<std::string> c{"x", "y", "theta", "vx", "vy", "omega", "Fx", "Fy", "Mz"};
  if (restraints.hasDeclared()) c.insert(c.end(), {"Rx", "Ry", "Rz"});
  if (hinged) c.insert(c.end(), {"hinge_Fx", "hinge_Fy"});
  for (auto& k : restraints.seriesColumns()) c.push_back(std::move(k));
  return c;
}

std::vector<std::string> rigidSeriesUnits(const Restraints& restraints, bool hinged) {
  std::vector<std::string> u{"m", "m", "rad", "m/s", "m/s", "rad/s", "N/m", "N/m", "N m/m"};
  if (restraints.hasDeclared()) u.insert(u.end(), {"N/m", "N/m", "N m/m"});
  if (hinged) u.insert(u.end(), {"N/m", "N/m"});
  for (auto& k : restraints.seriesUnits()) u.push_back(std::move(k));
  return u;
}

std::vector<Quantity> rigidProperties(const RigidBody& b, const Restraints* restraints) {
  const RectangleSpec& s = b.spec();
  std::vector<Quantity> q{{"width", s.width, "m"},
                          {"height", s.height, "m"},
                          {"initial_x", s.centre.x(), "m"},
                          {"initial_y", s.centre.y(), "m"},
                          {"initial_angle", s.angle, "rad"},
                          {"density", s.density, "kg/m^3"},
                          {"mass", b.mass(), "kg/m"},
                          {"inertia", b.inertia(), "kg m^2/m"},
                          {"lattice_inertia", b.latticeInertia(), "kg m^2/m"},
                          {"particles", static_cast<double>(b.particles().size()), "1"}};
  if (const auto* c = restraints ? dynamic_cast<const WallContact*>(restraints->contact()) : nullptr) {
    q.push_back({"contact_stiffness", c->spec().stiffness, "N/m^2"});
    q.push_back({"contact_damping", c->spec().damping, "N s/m^2"});
  }
  return q;
}

void appendRigidSeries(std::vector<double>& row, const RigidState& s, const Load& hydro, const Restraints& restraints,
                       const std::optional<Vec2>& hinge_reaction) {
  row.insert(row.end(), {s.centre.x(), s.centre.y(), s.angle, s.velocity.x(), s.velocity.y(), s.angular_velocity,
                         hydro.force.x(), hydro.force.y(), hydro.moment});
  if (restraints.hasDeclared()) {
    const Load r = restraints.declaredLoad(s);
    row.insert(row.end(), {r.force.x(), r.force.y(), r.moment});
  }
  if (hinge_reaction) row.insert(row.end(), {hinge_reaction->x(), hinge_reaction->y()});
  restraints.appendSeries(s, row);
}

}  // namespace mps2d::bodies
