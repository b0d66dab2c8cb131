#include "bodies/registry.hpp"

#include <mutex>
#include <stdexcept>

#include "bodies/body_options.hpp"
#include "bodies/equation_of_motion.hpp"
#include "bodies/hull_pressure.hpp"
#include "bodies/passive_solid.hpp"
#include "integrators/registry.hpp"

namespace mps2d::bodies {

namespace {

std::string integratorPrefix(const std::string& prefix) { return prefix + ".integrator"; }

// ---- passive_solid (Koshizuka & Oka, eqs 18-23)

void declarePassive(po::options_description&, const std::string&) {}
void validatePassive(const po::variables_map&, const OptionSource&, const std::string&, double) {}

std::unique_ptr<FloatingBody> buildPassive(const std::string& name, const std::string&, const BodySpec& spec,
                                           RigidBody body, BodyBuildContext& ctx) {
  // Fluid of the body's density: predictor, eq 9 and correction treat them as water.
  const double rho = spec.shape.density;
  addBodyParticles(body, ctx, [rho](std::size_t) { return std::pair{Role::Fluid, rho}; });
  return std::make_unique<PassiveSolidBody>(name, std::move(body), spec.constraints, spec.makeRestraints());
}

// ---- equation_of_motion (Sueyoshi, eqs 14-17)

void declareEquationOfMotion(po::options_description& d, const std::string& prefix) {
  addOption<std::string>(d, prefix, "hull_pressure", "face", "",
                         "where eqs 16-17 take the pressure: particle (as written, l0/2 inside the hull), face "
                         "(carried to the hull face by dP/dn = rho g.n) or band (at the face, the linear "
                         "least-squares fit of the fluid's pressures within 3 l0)");
  addOption<double>(d, prefix, "acceleration_filter", RigidBody::kAccelerationFilter, "s",
                    "time constant of the first-order low-pass on the rigid acceleration fed to the dummies' "
                    "wall condition dP/dn = rho (g - a).n (0: unfiltered)");
  addOption<double>(d, prefix, "force_filter", 0.0, "s",
                    "time constant of a first-order low-pass on the hull force and moment of eqs 16-17 before "
                    "eqs 14-15 use them (0: off); it lags a motion of period T by atan(2 pi tau / T)");
  addOption<std::string>(d, prefix, "added_mass", "off", "",
                         "added-mass correction of eqs 14-15 against the staggered coupling's instability for "
                         "light bodies, (M + M_a) a = F + m g + M_a a_previous: off, estimate (M_a of the body's "
                         "projections in unbounded fluid: heave rho pi B^2/4, sway rho pi H^2/4, roll rho pi "
                         "max(B,H)^4/128, B the width, H the height) or a factor on that estimate (0..100)");
  integrators::declareIntegratorOptions(d, integratorPrefix(prefix));
}

void validateEquationOfMotion(const po::variables_map& vm, const OptionSource& src, const std::string& prefix,
                              double l0) {
  // Opposite faces need particles of their own for eqs 16-17.
  for (const char* k : {"width", "height"}) {
    const double v = getOption<double>(vm, prefix, k);
    if (v < 2.0 * l0 * (1.0 - 1e-9))
      badValue(src, joinKey(prefix, k), v, "an equation_of_motion body must be at least 2 l0 thick");
  }
  getChoice(vm, src, prefix, "hull_pressure", hullPressureNames());
  getInRange(vm, src, prefix, "acceleration_filter", 0.0, 1.0);
  getInRange(vm, src, prefix, "force_filter", 0.0, 1.0);
  parseAddedMassFactor(getOption<std::string>(vm, prefix, "added_mass"), src, joinKey(prefix, "added_mass"));
  integrators::readIntegratorOptions(vm, src, integratorPrefix(prefix));
}

std::unique_ptr<FloatingBody> buildEquationOfMotion(const std::string& name, const std::string& prefix,
                                                    const BodySpec& spec, RigidBody body, BodyBuildContext& ctx) {
  // The outer ring is in eq 9 like a wall (Fig. 6), the rest fills its
  // number density. Their density is the fluid's: in the pair density
  // 2/(rho_i + rho_j) of eq 9 and in the wall condition rho_i (g - a).n of
  // the core's dummies a ring particle stands for the fluid at the hull, as
  // a tank wall particle does.
  const double rho = ctx.fluid_density;
  body.setAccelerationFilter(getOption<double>(ctx.vm, prefix, "acceleration_filter"));
  addBodyParticles(body, ctx, [&body, rho](std::size_t k) {
    return std::pair{body.layer(k) == 0 ? Role::Boundary : Role::Dummy, rho};
  });
  pairDummiesWithRing(body, ctx.particles);
  const auto& vm = ctx.vm;
  auto integ = integrators::makeIntegrator(integrators::readIntegratorOptions(vm, ctx.src, integratorPrefix(prefix)));
  HullPressureSettings hull;
  hull.where = hullPressureFromName(getOption<std::string>(vm, prefix, "hull_pressure"));
  hull.fluid_density = ctx.fluid_density;
  const double c = parseAddedMassFactor(getOption<std::string>(vm, prefix, "added_mass"), ctx.src,
                                       joinKey(prefix, "added_mass"));
  auto eom = std::make_unique<EquationOfMotionBody>(name, std::move(body), spec.constraints, spec.makeRestraints(),
                                                    std::move(integ), hull);
  if (c > 0.0) {
    AddedMass ma = addedMassEstimate(spec.shape, ctx.fluid_density);
    ma.sway *= c;
    ma.heave *= c;
    ma.roll *= c;
    eom->setAddedMass(ma);
  }
  eom->setForceFilter(getOption<double>(vm, prefix, "force_filter"));
  return eom;
}

// ---- the registry

/// The models, built-in ones first. A function-local static (no global,
/// and no static-initialisation order to get wrong: it is filled on first
/// use, whoever calls first), guarded by its mutex because registerBodyModel
/// may be called from any thread.
struct Registry {
  std::mutex mutex;
  std::vector<BodyModel> models;
};

Registry& registry() {
  static Registry r{{},
                    {{"passive_solid", declarePassive, validatePassive, buildPassive},
                     {"equation_of_motion", declareEquationOfMotion, validateEquationOfMotion,
                      buildEquationOfMotion}}};
  return r;
}

/// A copy of the model (the registry's vector may grow meanwhile).
BodyModel findModel(const std::string& model, const OptionSource& src, const std::string& prefix) {
  Registry& r = registry();
  std::string list;
  {
    std::lock_guard<std::mutex> lock(r.mutex);
    for (const auto& m : r.models)
      if (model == m.name) return m;
    for (const auto& m : r.models) list += (list.empty() ? "" : ", ") + m.name;
  }
  badValue(src, joinKey(prefix, "model"), model, "unknown name; valid names are: " + list);
}

}  // namespace

void registerBodyModel(BodyModel model) {
  if (model.name.empty()) throw std::invalid_argument("registerBodyModel: empty model name");
  if (!model.build) throw std::invalid_argument("registerBodyModel: body model '" + model.name + "' has no build function");
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  for (const auto& m : r.models)
    if (m.name == model.name)
      throw std::invalid_argument("registerBodyModel: body model '" + model.name + "' is already registered");
  r.models.push_back(std::move(model));
}

std::vector<std::string> bodyModelNames() {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  std::vector<std::string> names;
  for (const auto& m : r.models) names.push_back(m.name);
  return names;
}

void declareBodyOptions(po::options_description& d, const std::string& prefix, const std::string& model,
                        const OptionSource& src) {
  const BodyModel m = findModel(model, src, prefix);
  declareRigidBodyOptions(d, prefix);
  if (m.declare) m.declare(d, prefix);
}

void validateBodyOptions(const po::variables_map& vm, const OptionSource& src, const std::string& prefix,
                         double l0) {
  const BodyModel m = findModel(getOption<std::string>(vm, prefix, "model"), src, prefix);
  readRigidBodyOptions(vm, src, prefix, l0);
  if (m.validate) m.validate(vm, src, prefix, l0);
}

std::unique_ptr<FloatingBody> buildBody(const std::string& name, const std::string& prefix, BodyBuildContext& ctx) {
  validateBodyOptions(ctx.vm, ctx.src, prefix, ctx.l0);
  const BodyModel m = findModel(getOption<std::string>(ctx.vm, prefix, "model"), ctx.src, prefix);
  BodySpec spec = readRigidBodyOptions(ctx.vm, ctx.src, prefix, ctx.l0);
  RigidBody body(spec.shape, ctx.l0);
  if (spec.wall_contact && !ctx.contact_solids.empty()) {
    auto& c = spec.contact;
    c.solids = ctx.contact_solids;
    c.half_size = 0.5 * Vec2(spec.shape.width, spec.shape.height);
    c.stiffness = spec.contact_stiffness;
    if (c.stiffness == 0.0) {
      if (!(ctx.dt > 0.0)) throw std::logic_error("buildBody: the automatic contact stiffness needs ctx.dt");
      c.stiffness = automaticContactStiffness(body.mass(), ctx.dt);
    }
    c.damping = contactDamping(spec.contact_damping_ratio, c.stiffness, body.mass());
  }
  // An initial state the constraints allow: validation has refused initial
  // velocities they would discard; for a hinged body this sets the centre
  // velocity omega k x (c - h).
  MotionConstraints(spec.constraints, body.state()).enforce(body.state(), body.state());
  body.newStep();
  return m.build(name, prefix, spec, std::move(body), ctx);
}

void addBodyParticles(RigidBody& body, BodyBuildContext& ctx,
                      const std::function<std::pair<Role, double>(std::size_t k)>& particle) {
  std::vector<std::size_t> idx;
  idx.reserve(body.referenceShape().size());
  for (std::size_t k = 0; k < body.referenceShape().size(); ++k) {
    const Vec2 x = body.positionOf(k, body.state());
    const auto [role, rho] = particle(k);
    idx.push_back(ctx.particles.add(Kind::Body, role, x, RigidBody::velocityAt(body.state(), x), rho, ctx.group));
  }
  body.setParticles(std::move(idx));
}

/// Gives each dummy of an equation-of-motion body the ring particle it stands
/// behind (Particles::boundary_of): the nearest one in the body frame, the
/// lowest index on a tie (the scene's rule for tank dummies). The core's
/// Neumann dummies are then dry (P = 0) behind a ring particle on the free
/// surface, as behind a tank wall above the water line. Without it every
/// dummy was wet, and one above the water line carried the hydrostatic
/// extrapolation P_i + rho g (y_i - y_j) < 0 into eq 9's known term and the
/// gradient's minimum pressure next to the hull. The body is rigid, so the
/// pairing made here holds for the whole run.
void pairDummiesWithRing(const RigidBody& body, Particles& p) {
  const auto& q = body.referenceShape();
  const auto& idx = body.particles();
  std::vector<std::size_t> ring;
  for (std::size_t k = 0; k < q.size(); ++k)
    if (body.layer(k) == 0) ring.push_back(k);
  for (std::size_t k = 0; k < q.size(); ++k) {
    if (body.layer(k) == 0) continue;
    std::size_t best = ring.front();
    double bd = (q[best] - q[k]).squaredNorm();
    for (std::size_t r : ring) {
      const double d = (q[r] - q[k]).squaredNorm();
      if (d < bd - 1e-12 * bd || (d <= bd + 1e-12 * bd && idx[r] < idx[best])) bd = d, best = r;
    }
    p.boundary_of[idx[k]] = static_cast<std::int64_t>(idx[best]);
  }
}

}  // namespace mps2d::bodies
