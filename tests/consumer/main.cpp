// A program outside mps2d's source tree, built against an installed mps2d
// (find_package(mps2d), mps2d::app and mps2d::bodies), that adds a body
// model of its own through bodies::registerBodyModel and runs a scene with
// it: the README's "Adding a body model" walk-through, run as the ctest
// install_consumer.
//
// The model, `held`: a rectangular body held at its initial position. Its
// outer ring of particles is a wall in the pressure equation (Role::Boundary,
// like an equation-of-motion hull, seed Fig. 6), its inner layers dummies;
// each step it puts its particles back from the reference shape at rest and
// integrates the pressure over its hull (seed eqs 16-17, hullPressureLoad)
// for its series columns. One key of its own, hull_pressure (as
// equation_of_motion's), and a check that refuses an initial velocity.
//
// Checks (each failure is printed; exit 1 if any):
//  - the registry lists the built-in models, then `held`; registering
//    `held` twice is refused;
//  - bad [body.NAME] input reaches the model's declare and validate: an
//    unknown model lists `held` among the valid ones, a bad hull_pressure
//    and an initial velocity are InputErrors naming file, key and value;
//  - a still-water run of 50 steps (l0 = 0.02 m) with a held block
//    half-immersed: completes, every pressure solve iterates and converges,
//    the block's particles never leave their initial positions (exact:
//    they are rebuilt from the same state) and stay at rest, and the
//    block's series reach the run's CSV;
//  - the vertical pressure force on the block over the last 25 steps is
//    its buoyancy rho g W d (Archimedes, d = 0.04 m of draft) within 15 %:
//    at l0 = 0.02 m the free-surface layer's excess pressure (README,
//    "Known weakness": 0.17 rho g l0, bounded by 0.25 rho g l0 in
//    test_validation_still_water) is 0.005 m of head, 12.5 % of the draft.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/runner.hpp"
#include "app/scene.hpp"
#include "bodies/body_series.hpp"
#include "bodies/hull_pressure.hpp"
#include "bodies/registry.hpp"
#include "core/floating_body.hpp"
#include "mps2d/version.hpp"

namespace mb = mps2d::bodies;
using mps2d::Vec2;

namespace {

/// A rigid body that does not move: state and state0 stay the initial state.
class HeldBody final : public mps2d::FloatingBody {
 public:
  HeldBody(std::string name, mb::RigidBody body, mb::HullPressureSettings hull)
      : name_(std::move(name)), body_(std::move(body)), faces_(mb::hullFaces(body_)), hull_(hull) {}

  const std::string& name() const override { return name_; }
  std::string model() const override { return "held"; }
  void beginStep(double) override { body_.newStep(); }
  void endStep(mps2d::BodyStepContext& ctx) override {
    // Rebuilt from the reference shape at the (unchanged) state: positions
    // exact, velocities and rigid accelerations zero.
    body_.place(ctx.particles, ctx.dt);
    hull_.gravity = ctx.gravity;
    hydro_ = mb::hullPressureLoad(ctx.particles, body_.particles(), faces_, body_.l0(), body_.state().angle,
                                  body_.state().centre, hull_);
  }
  const mps2d::RigidState& state() const override { return body_.state(); }
  std::vector<std::string> seriesColumns() const override { return mb::rigidSeriesColumns(mb::Restraints{}, false); }
  void appendSeries(std::vector<double>& row) const override {
    mb::appendRigidSeries(row, body_.state(), hydro_, mb::Restraints{}, std::nullopt);
  }
  void saveState(mps2d::NamedState& out) const override {
    body_.saveState(out);
    out.put("hydro_force", hydro_.force);
    out.put("hydro_moment", {hydro_.moment});
  }
  void restoreState(const mps2d::NamedState& in) override {
    mps2d::NamedState layout;
    saveState(layout);
    in.requireLayoutOf(layout, "body '" + name_ + "' (held)");
    body_.restoreState(in);
    hydro_.force = in.vec2("hydro_force");
    hydro_.moment = in.scalar("hydro_moment");
  }

  const mb::RigidBody& body() const { return body_; }
  const mb::Load& hydrodynamicLoad() const { return hydro_; }

 private:
  std::string name_;
  mb::RigidBody body_;
  std::vector<mb::HullFace> faces_;
  mb::HullPressureSettings hull_;
  mb::Load hydro_;
};

/// The registry entry: name, own keys, their check, the factory.
mb::BodyModel heldModel() {
  mb::BodyModel m;
  m.name = "held";
  m.declare = [](mps2d::po::options_description& d, const std::string& prefix) {
    mps2d::addOption<std::string>(d, prefix, "hull_pressure", "face", "",
                                  "where the hull load takes the pressure: particle or face");
  };
  m.validate = [](const mps2d::po::variables_map& vm, const mps2d::OptionSource& src, const std::string& prefix,
                  double) {
    mps2d::getChoice(vm, src, prefix, "hull_pressure", mb::hullPressureNames());
    for (const char* k : {"vx", "vy", "omega"}) {
      const double v = mps2d::getOption<double>(vm, prefix, k);
      if (v != 0.0) mps2d::badValue(src, mps2d::joinKey(prefix, k), v, "a held body does not move");
    }
  };
  m.build = [](const std::string& name, const std::string& prefix, const mb::BodySpec&, mb::RigidBody body,
               mb::BodyBuildContext& ctx) -> std::unique_ptr<mps2d::FloatingBody> {
    const double rho = ctx.fluid_density;
    mb::addBodyParticles(body, ctx, [&body, rho](std::size_t k) {
      return std::pair{body.layer(k) == 0 ? mps2d::Role::Boundary : mps2d::Role::Dummy, rho};
    });
    mb::pairDummiesWithRing(body, ctx.particles);
    mb::HullPressureSettings hull;
    hull.where = mb::hullPressureFromName(mps2d::getOption<std::string>(ctx.vm, prefix, "hull_pressure"));
    hull.fluid_density = ctx.fluid_density;
    return std::make_unique<HeldBody>(name, std::move(body), hull);
  };
  return m;
}

constexpr double kL0 = 0.02, kRho = 1000.0, kG = 9.81;
constexpr double kWidth = 0.12, kHeight = 0.08, kCentreY = 0.16, kLevel = 0.16;
constexpr double kDraft = kLevel - (kCentreY - kHeight / 2);  // 0.04 m
constexpr int kSteps = 50;

// Still water 0.16 m deep in a 0.4 m tank, the block centred on the surface.
std::string scene(const std::string& body_extra) {
  return "[domain]\nl0 = 0.02\n\n[fluid]\ndensity = 1000\n\n[time]\nend_time = 0.05\ndt = 1e-3\n\n"
         "[output]\nsnapshot_interval = 0.05\nstem = held\n\n"
         "[tank.main]\nwidth = 0.4\nheight = 0.3\n\n"
         "[water.body]\nx = 0\ny = 0\nwidth = 0.4\nheight = 0.16\n\n"
         "[body.block]\nx = 0.2\ny = 0.16\nwidth = 0.12\nheight = 0.08\ndensity = 500\n" +
         body_extra;
}

int failures = 0;
void check(bool ok, const std::string& what) {
  std::cout << (ok ? "ok:   " : "FAIL: ") << what << "\n";
  if (!ok) ++failures;
}
bool has(const std::string& s, const std::string& what) { return s.find(what) != std::string::npos; }

// The InputError parseScene throws for `text` (empty if none).
std::string inputErrorOf(const std::string& text) {
  try {
    mps2d::parseScene(text, "consumer.ini");
  } catch (const mps2d::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: consumer OUTDIR\n";
    return 2;
  }
  const std::filesystem::path outdir = argv[1];
  std::cout << "mps2d " << mps2d::kVersion << "\n";

  mb::registerBodyModel(heldModel());
  check(mb::bodyModelNames() == std::vector<std::string>{"passive_solid", "equation_of_motion", "held"},
        "registry lists passive_solid, equation_of_motion, held");
  bool refused = false;
  try {
    mb::registerBodyModel(heldModel());
  } catch (const std::invalid_argument&) {
    refused = true;
  }
  check(refused, "registering held twice is refused");

  const std::string unknown = inputErrorOf(scene("model = floaty\n"));
  check(has(unknown, "consumer.ini") && has(unknown, "body.block.model") && has(unknown, "floaty") &&
            has(unknown, "held"),
        "unknown model lists held: " + unknown);
  const std::string bad_choice = inputErrorOf(scene("model = held\nhull_pressure = middle\n"));
  check(has(bad_choice, "body.block.hull_pressure") && has(bad_choice, "middle"),
        "held's own key is checked: " + bad_choice);
  const std::string moving = inputErrorOf(scene("model = held\nvy = 0.5\n"));
  check(has(moving, "body.block.vy") && has(moving, "0.5") && has(moving, "does not move"),
        "held's validate refuses an initial velocity: " + moving);

  const auto d = mps2d::parseScene(scene("model = held\n"), "consumer.ini");
  std::vector<Vec2> initial;  // the block's particle positions after the build
  double max_shift = 0.0, max_speed = 0.0, fy_sum = 0.0;
  int fy_samples = 0, unconverged = 0, no_iterations = 0;
  mps2d::RunControl ctl;
  ctl.on_step = [&](const mps2d::Simulation& sim, const mps2d::StepReport& r) {
    const auto* held = dynamic_cast<const HeldBody*>(sim.bodies().at(0).get());
    if (!held) throw std::runtime_error("body 0 is not a HeldBody");
    const auto& p = sim.particles();
    const auto& idx = held->body().particles();
    if (initial.empty())
      for (std::size_t k = 0; k < idx.size(); ++k) initial.push_back(held->body().positionOf(k, held->state()));
    for (std::size_t k = 0; k < idx.size(); ++k) {
      max_shift = std::max(max_shift, (p.pos[idx[k]] - initial[k]).norm());
      max_speed = std::max(max_speed, p.vel[idx[k]].norm());
    }
    if (!r.pressure.converged) ++unconverged;
    if (r.pressure.iterations == 0) ++no_iterations;
    if (r.step > kSteps / 2) fy_sum += held->hydrodynamicLoad().force.y(), ++fy_samples;
  };
  const mps2d::RunSummary s = mps2d::runScene(d, outdir, ctl);
  check(s.completed, "run completed" + (s.failure.empty() ? std::string() : ": " + s.failure));
  check(s.steps == kSteps, "steps = " + std::to_string(s.steps));
  check(unconverged == 0 && no_iterations == 0 && s.cg_iterations > 0,
        "every pressure solve iterated and converged (" + std::to_string(s.cg_iterations) + " CG iterations)");
  check(!initial.empty() && max_shift == 0.0 && max_speed == 0.0,
        "block stayed put: largest shift " + std::to_string(max_shift) + " m, speed " + std::to_string(max_speed) +
            " m/s");

  std::ifstream csv(s.csv);
  std::string header;
  std::getline(csv, header);
  check(has(header, "block_Fy") && has(header, "block_x"), "CSV " + s.csv.string() + " has block_x, block_Fy");

  const double fy = fy_samples ? fy_sum / fy_samples : 0.0;
  const double buoyancy = kRho * kG * kWidth * kDraft;
  std::cout << "[measured] mean Fy over steps 26-50 = " << fy << " N/m, buoyancy rho g W d = " << buoyancy
            << " N/m, ratio " << fy / buoyancy << "\n";
  check(std::abs(fy - buoyancy) <= 0.15 * buoyancy, "Fy within 15 % of the buoyancy");

  std::cout << (failures ? "FAILED" : "PASSED") << " (" << failures << " failures)\n";
  return failures ? 1 : 0;
}
