#include "bodies/body_options.hpp"

#include <cmath>
#include <sstream>

#include "bodies/rigid_math.hpp"

namespace mps2d::bodies {

Restraints BodySpec::makeRestraints() const {
  Restraints r;
  for (const auto& s : springs) r.add(std::make_unique<LinearSpring>(s));
  for (std::size_t i = 0; i < moorings.size(); ++i)
    r.add(std::make_unique<TensionLine>(moorings[i], "mooring" + std::to_string(i + 1) + "_T"));
  if (linear_damping > 0.0) r.add(std::make_unique<LinearDamper>(linear_damping));
  if (angular_damping > 0.0) r.add(std::make_unique<AngularDamper>(angular_damping));
  if (wall_contact && !contact.solids.empty()) r.setContact(std::make_unique<WallContact>(contact));
  return r;
}

namespace {

/// A key with no default that the scene may leave out (the hinge).
void addOptional(po::options_description& d, const std::string& prefix, const std::string& key,
                 const std::string& unit, const std::string& desc) {
  d.add_options()(joinKey(prefix, key).c_str(), po::value<double>(), describe(desc + " (optional)", unit).c_str());
}

double finite(const po::variables_map& vm, const OptionSource& src, const std::string& prefix, const std::string& key) {
  const double v = getOption<double>(vm, prefix, key);
  if (!std::isfinite(v)) badValue(src, joinKey(prefix, key), v, "must be a finite number");
  return v;
}

double nonNegative(const po::variables_map& vm, const OptionSource& src, const std::string& prefix,
                   const std::string& key) {
  const double v = finite(vm, src, prefix, key);
  if (v < 0.0) badValue(src, joinKey(prefix, key), v, "must not be negative");
  return v;
}


}  // namespace

void declareRigidBodyOptions(po::options_description& d, const std::string& p) {
  addRequired<std::string>(d, p, "model", "", "floating-body model: passive_solid or equation_of_motion");
  addRequired<double>(d, p, "x", "m", "centre of the rectangle, x");
  addRequired<double>(d, p, "y", "m", "centre of the rectangle, y");
  addRequired<double>(d, p, "width", "m", "width (a whole number of l0)");
  addRequired<double>(d, p, "height", "m", "height (a whole number of l0)");
  addOption<double>(d, p, "angle", 0.0, "deg", "initial angle, counter-clockwise");
  addRequired<double>(d, p, "density", "kg/m^3", "density of the body");
  addOption<double>(d, p, "vx", 0.0, "m/s", "initial velocity of the centre, x");
  addOption<double>(d, p, "vy", 0.0, "m/s", "initial velocity of the centre, y");
  addOption<double>(d, p, "omega", 0.0, "rad/s", "initial angular velocity, counter-clockwise");
  addOptional(d, p, "hinge_x", "m", "fixed hinge the body rotates about, x (give hinge_y too)");
  addOptional(d, p, "hinge_y", "m", "fixed hinge the body rotates about, y (give hinge_x too)");
  addOption<bool>(d, p, "lock_x", false, "", "no motion of the centre in x");
  addOption<bool>(d, p, "lock_y", false, "", "no motion of the centre in y");
  addOption<bool>(d, p, "lock_rotation", false, "", "no rotation");
  addOption<double>(d, p, "release_time", 0.0, "s",
                    "the body is held at its initial position and angle, at rest, over every step starting "
                    "before this time (its hull force still computed and recorded), so that the lattice settles "
                    "first; it moves from the first step starting at or after it (0: free from the start)");
  addOption<std::string>(d, p, "springs", "", "",
                         "linear springs 'ax ay bx by k L0; ...': anchor (world) [m], attachment (body frame, from "
                         "the centre) [m], stiffness [N/m per m of depth], rest length [m]");
  addOption<std::string>(d, p, "moorings", "", "",
                         "tension-only mooring lines 'ax ay bx by k L0; ...' (as springs): tension k (L - L0) when "
                         "taut, nothing when slack (L <= L0); series columns mooring1_T, ... [N/m per m of depth]");
  addOption<std::string>(d, p, "hold", "declared", "",
                         "which declared holds act: declared (every hinge and mooring line given), hinge (the hinge "
                         "only, needs hinge_x and hinge_y), moorings (the mooring lines only, needs moorings), free "
                         "(neither); springs and dampers always act");
  addOption<double>(d, p, "linear_damping", 0.0, "N s/m per m", "linear damper on the centre, F = -c v");
  addOption<double>(d, p, "angular_damping", 0.0, "N m s per m", "angular damper, M = -c omega");
  addOption<bool>(d, p, "wall_contact", true, "",
                  "penalty contact of the body's outline with the static tanks' inner faces and blocks' outer "
                  "faces (series columns contact_Fx, contact_Fy)");
  addOption<double>(d, p, "contact_stiffness", 0.0, "N/m per m",
                    "contact spring per contact point; 0: automatic, m (2 pi / (20 dt))^2 (a contact lasts 10 "
                    "fluid steps)");
  addOption<double>(d, p, "contact_damping_ratio", 0.5, "",
                    "contact dashpot as a fraction of critical, c = 2 zeta sqrt(k m) (0: elastic)");
}

std::vector<std::string> holdNames() { return {"declared", "hinge", "moorings", "free"}; }

BodySpec readRigidBodyOptions(const po::variables_map& vm, const OptionSource& src, const std::string& p,
                              double l0) {
  BodySpec b;
  auto& s = b.shape;
  s.centre = Vec2(finite(vm, src, p, "x"), finite(vm, src, p, "y"));
  s.width = getWholeSpacings(vm, src, p, "width", l0);
  s.height = getWholeSpacings(vm, src, p, "height", l0);
  s.angle = degToRad(finite(vm, src, p, "angle"));
  s.density = finite(vm, src, p, "density");
  if (!(s.density > 0.0)) badValue(src, joinKey(p, "density"), s.density, "must be positive");
  s.velocity = Vec2(finite(vm, src, p, "vx"), finite(vm, src, p, "vy"));
  s.angular_velocity = finite(vm, src, p, "omega");

  auto& c = b.constraints;
  const bool hx = vm.count(joinKey(p, "hinge_x")) > 0, hy = vm.count(joinKey(p, "hinge_y")) > 0;
  if (hx != hy) {
    const std::string given = hx ? "hinge_x" : "hinge_y", other = hx ? "hinge_y" : "hinge_x";
    badValue(src, joinKey(p, given), getOption<double>(vm, p, given),
             "a hinge needs both hinge_x and hinge_y; " + joinKey(p, other) + " is missing");
  }
  const std::string hold = getChoice(vm, src, p, "hold", holdNames());
  const std::string moorings_text = getOption<std::string>(vm, p, "moorings");
  b.moorings = parseMoorings(moorings_text, src, joinKey(p, "moorings"));
  if (hold == "hinge" && !hx)
    badValue(src, joinKey(p, "hold"), hold, "needs a hinge: give " + joinKey(p, "hinge_x") + " and " +
                                                joinKey(p, "hinge_y"));
  if (hold == "moorings" && b.moorings.empty())
    badValue(src, joinKey(p, "hold"), hold, "needs mooring lines: give " + joinKey(p, "moorings"));
  if (hx && (hold == "declared" || hold == "hinge"))
    c.hinge = Vec2(finite(vm, src, p, "hinge_x"), finite(vm, src, p, "hinge_y"));
  if (hold == "hinge" || hold == "free") b.moorings.clear();
  c.lock_x = getOption<bool>(vm, p, "lock_x");
  c.lock_y = getOption<bool>(vm, p, "lock_y");
  c.lock_rotation = getOption<bool>(vm, p, "lock_rotation");
  c.release_time = nonNegative(vm, src, p, "release_time");
  for (const char* k : {"lock_x", "lock_y"})
    if (c.hinge && getOption<bool>(vm, p, k))
      badValue(src, joinKey(p, k), "true", "a hinged body's centre moves on a circle about the hinge; it cannot "
                                           "also be locked in x or y");

  // An initial velocity the constraints would discard is a mistake in the scene.
  auto mustBeZero = [&](const char* key, bool constrained, const std::string& why) {
    const double v = getOption<double>(vm, p, key);
    if (constrained && v != 0.0) badValue(src, joinKey(p, key), v, why);
  };
  mustBeZero("vx", c.hinge.has_value(), "a hinged body's centre velocity follows from omega; leave vx at 0");
  mustBeZero("vy", c.hinge.has_value(), "a hinged body's centre velocity follows from omega; leave vy at 0");
  mustBeZero("vx", c.lock_x, "must be 0 with lock_x = true");
  mustBeZero("vy", c.lock_y, "must be 0 with lock_y = true");
  mustBeZero("omega", c.lock_rotation, "must be 0 with lock_rotation = true");
  const bool held = c.release_time > 0.0;
  mustBeZero("vx", held, "a body held until release_time starts at rest; leave vx at 0");
  mustBeZero("vy", held, "a body held until release_time starts at rest; leave vy at 0");
  mustBeZero("omega", held, "a body held until release_time starts at rest; leave omega at 0");

  b.springs = parseSprings(getOption<std::string>(vm, p, "springs"), src, joinKey(p, "springs"));
  b.linear_damping = nonNegative(vm, src, p, "linear_damping");
  b.angular_damping = nonNegative(vm, src, p, "angular_damping");
  b.wall_contact = getOption<bool>(vm, p, "wall_contact");
  b.contact_stiffness = nonNegative(vm, src, p, "contact_stiffness");
  b.contact_damping_ratio = nonNegative(vm, src, p, "contact_damping_ratio");
  if (b.contact_damping_ratio > 10.0)
    badValue(src, joinKey(p, "contact_damping_ratio"), b.contact_damping_ratio,
             "must be at most 10 (an overdamped contact this stiff is beyond the explicit integrators)");
  return b;
}

}  // namespace mps2d::bodies
