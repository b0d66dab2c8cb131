// The divergence checks (core/simulation.hpp, HealthSettings) stop a run at
// its first bad step, on a provoked divergence: still water in the section
// 3.1 tank with a fixed step of 0.02 s (Courant number of the first step
// 0.6 and rising; it leaves the tank at step 5 when nothing stops it earlier).
// A stopped run keeps what it wrote, its status says "failed: ..." beside
// the failure record (failure_check, failure_time, failure_step) and the
// snapshot of the failed state is marked with the reason. Each case's
// failing step is checked against a reference computed here from the
// particles of a run stepped one step at a time with the checks off: the
// first step at which the quantity (Courant number, energy gain, position
// outside the domain) is beyond its limit.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <functional>

#include "app/runner.hpp"
#include "h5_support.hpp"
#include "validation_support.hpp"

using namespace mps2d;
namespace fs = std::filesystem;

namespace {

const std::vector<std::string> kProvoked = {"time.dt=0.02", "time.end_time=0.5", "output.stem=sw"};

struct Outcome {
  RunSummary summary;
  std::string status, last_snapshot_failure;
  std::string failure_check;  ///< the file's record
  double failure_time = -1;
  long failure_step = -1;
  std::size_t snapshots = 0;
};

Outcome runStillWater(const std::string& tag, std::vector<std::string> sets) {
  sets.insert(sets.end(), kProvoked.begin(), kProvoked.end());
  const auto d = readScene(validation::dataPath("still_water.ini"), sets);
  const fs::path out = fs::temp_directory_path() / ("mps2d_div_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(out);
  Outcome o;
  o.summary = runScene(d, out, RunControl{});
  const fs::path h5 = out / "sw.h5";
  o.status = h5test::stringAttribute(h5, "/", "status");
  if (!o.summary.completed) {
    o.failure_check = h5test::stringAttribute(h5, "/", "failure_check");
    o.failure_time = h5test::doubleAttribute(h5, "/", "failure_time");
    o.failure_step = h5test::int64Attribute(h5, "/", "failure_step");
  }
  const auto names = h5test::snapshotNames(h5);
  o.snapshots = names.size();
  if (!names.empty()) o.last_snapshot_failure = h5test::stringAttribute(h5, "/snapshots/" + names.back(), "failure");
  fs::remove_all(out);
  return o;
}

void expectMarkedFailure(const Outcome& o, FailureCheck check) {
  ASSERT_FALSE(o.summary.completed);
  ASSERT_TRUE(o.summary.failure_check.has_value()) << o.summary.failure;
  EXPECT_EQ(failureCheckName(*o.summary.failure_check), std::string(failureCheckName(check))) << o.summary.failure;
  EXPECT_EQ(o.status, "failed: " + o.summary.failure);
  EXPECT_EQ(o.failure_check, failureCheckName(check));
  EXPECT_EQ(o.failure_step, o.summary.failure_step);
  EXPECT_EQ(o.failure_time, o.summary.failure_time);
  // A fixed step of 0.02 s from t = 0: step N ends at N dt (the health
  // checks look at the state after the step).
  EXPECT_NEAR(o.failure_time, 0.02 * static_cast<double>(o.failure_step), 1e-12);
  EXPECT_EQ(o.last_snapshot_failure, o.summary.failure);
  EXPECT_EQ(o.snapshots, 2u);  // t = 0 and the failed state
}

/// What the reference looks at after each step: true when the step's state
/// is beyond the limit. `before` is the state before the step.
using Beyond = std::function<bool(const Simulation& sim, const Particles& before, double dt)>;

/// The first step (1-based) whose state `beyond` flags, in the provoked
/// run stepped by hand with the Courant and energy checks off; -1 if none
/// within the run (the escape check, which cannot be switched off, ends it).
long firstStepBeyond(std::vector<std::string> sets, const Beyond& beyond) {
  sets.insert(sets.end(), {"health.max_courant=0", "health.max_energy_gain=0"});
  sets.insert(sets.end(), kProvoked.begin(), kProvoked.end());
  auto b = buildScene(readScene(validation::dataPath("still_water.ini"), sets));
  while (b.sim->time() < 0.5) {
    const Particles before = b.sim->particles();
    const double t0 = b.sim->time();
    try {
      b.sim->step();
    } catch (const SimulationError&) {
      // The failed state is kept in particles() and counted in stepCount():
      // the health checks look at a finished step.
      return beyond(*b.sim, before, b.sim->time() - t0) ? b.sim->stepCount() : -1;
    }
    if (beyond(*b.sim, before, b.sim->time() - t0)) return b.sim->stepCount();
  }
  return -1;
}

/// Largest fluid speed [m/s].
double fluidSpeed(const Particles& p) {
  double u = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.role[i] == Role::Fluid) u = std::max(u, p.vel[i].norm());
  return u;
}

}  // namespace

TEST(DivergenceChecks, NothingButTheEscapeCheckLetsTheBlowUpRunUntilAParticleLeaves) {
  // The overlap separation (CollisionSettings::overlap) slows this blow-up
  // by two steps (it parts the particles the first steps throw together);
  // off, the escape is what stops it.
  const std::vector<std::string> sets = {"solver.collision_overlap=0"};
  std::vector<std::string> off = sets;
  off.insert(off.end(), {"health.max_courant=0", "health.max_energy_gain=0"});
  const auto o = runStillWater("none", off);
  expectMarkedFailure(o, FailureCheck::ParticleEscaped);
  // Reference: the first step after which some particle lies outside the
  // domain box, from the positions themselves.
  const long ref = firstStepBeyond(sets, [](const Simulation& sim, const Particles&, double) {
    const auto& p = sim.particles();
    const Vec2 lo = sim.settings().domain_lo, hi = sim.settings().domain_hi;
    for (std::size_t i = 0; i < p.size(); ++i)
      if ((p.pos[i].array() < lo.array()).any() || (p.pos[i].array() > hi.array()).any()) return true;
    return false;
  });
  ASSERT_GT(ref, 0);
  EXPECT_EQ(o.summary.failure_step, ref);
}

TEST(DivergenceChecks, EnergyGainStopsTheBlowUpAtItsFirstStep) {
  // Step 1 creates 3.9 J/m of kinetic energy from rest, 540 times the
  // allowance (the floor 1e-3 M g l0 = 0.02 J/m); a stable step (dt = 0.01 s)
  // reaches 4.6, the shipped scenes at most 0.3 (README).
  const auto o = runStillWater("energy", {"health.max_courant=0"});
  expectMarkedFailure(o, FailureCheck::EnergyJump);
  // Reference: HealthSettings::max_energy_gain's balance from the fluid's
  // own energies (fixed walls do no work; no bodies in this scene).
  const double limit = HealthSettings{}.max_energy_gain;
  const long ref = firstStepBeyond({}, [limit](const Simulation& sim, const Particles& before, double) {
    const double l0 = sim.settings().l0;
    const Vec2 g = sim.settings().gravity;
    const Energies e0 = fluidEnergies(before, l0, g), e1 = fluidEnergies(sim.particles(), l0, g);
    double mass = 0;
    for (std::size_t i = 0; i < before.size(); ++i)
      if (before.role[i] == Role::Fluid) mass += before.density[i] * l0 * l0;
    const double allowance = std::max(e0.kinetic, 1e-3 * mass * g.norm() * l0);
    return (e1.kinetic + e1.potential) - (e0.kinetic + e0.potential) > limit * allowance;
  });
  ASSERT_GT(ref, 0);
  EXPECT_EQ(o.summary.failure_step, ref);
}

TEST(DivergenceChecks, CourantNumberStopsTheBlowUpBeforeItEscapes) {
  const auto o = runStillWater("courant", {"health.max_energy_gain=0"});
  expectMarkedFailure(o, FailureCheck::Courant);
  // Reference: u_max dt / l0 of the fluid after each step against
  // HealthSettings::max_courant.
  const double limit = HealthSettings{}.max_courant;
  const long ref = firstStepBeyond({}, [limit](const Simulation& sim, const Particles&, double dt) {
    return fluidSpeed(sim.particles()) * dt / sim.settings().l0 > limit;
  });
  ASSERT_GT(ref, 0);
  EXPECT_EQ(o.summary.failure_step, ref);
  // ... and it stops the run before the escape check would.
  const auto escape = runStillWater("courant_escape", {"health.max_energy_gain=0", "health.max_courant=0"});
  ASSERT_EQ(escape.summary.failure_check, FailureCheck::ParticleEscaped) << escape.summary.failure;
  EXPECT_LT(o.summary.failure_step, escape.summary.failure_step);
}

TEST(DivergenceChecks, StableLargeStepTripsNoCheck) {
  // dt = 0.01 s is large (Courant 0.16) but stable: it must run.
  auto d = readScene(validation::dataPath("still_water.ini"), {"time.dt=0.01"});
  auto b = buildScene(d);
  double worst_gain = 0.0, worst_courant = 0.0;
  for (int k = 0; k < 30; ++k) {
    const auto r = b.sim->step();
    worst_gain = std::max(worst_gain, r.energy_gain);
    worst_courant = std::max(worst_courant, r.courant);
  }
  std::printf("  dt = 0.01 s, 30 steps: largest energy gain %.2f of its allowance, Courant %.3f\n", worst_gain,
              worst_courant);
  EXPECT_LT(worst_gain, b.sim->settings().health.max_energy_gain);
  EXPECT_LT(worst_courant, b.sim->settings().health.max_courant);
}

TEST(DivergenceChecks, IntegratorFailureIsAFailedRunWithItsStatus) {
  // CVODE limited to one internal step per fluid step cannot follow the
  // body: its exception must go through the run's failure path (status
  // "failed: ...", snapshot marked), not leave the status at "running".
  const auto d = readScene(validation::dataPath("oscillating_tank.ini"),
                           {"domain.l0=0.02", "body.barge.model=equation_of_motion",
                            "body.barge.integrator.scheme=cvode_bdf", "body.barge.integrator.max_steps=1",
                            "time.end_time=0.05", "output.stem=ot"});
  const fs::path out = fs::temp_directory_path() / ("mps2d_div_cvode_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const auto s = runScene(d, out, RunControl{});
  ASSERT_FALSE(s.completed);
  EXPECT_NE(s.failure.find("at t = "), std::string::npos) << s.failure;
  ASSERT_EQ(s.failure_check, FailureCheck::Integrator) << s.failure;
  // The step never finished: its start time and its number.
  EXPECT_EQ(s.failure_step, s.steps + 1);
  EXPECT_EQ(s.failure_time, s.sim_time);
  const std::string status = h5test::stringAttribute(out / "ot.h5", "/", "status");
  EXPECT_EQ(status, "failed: " + s.failure);
  EXPECT_EQ(h5test::stringAttribute(out / "ot.h5", "/", "failure_check"), "integrator");
  EXPECT_EQ(h5test::int64Attribute(out / "ot.h5", "/", "failure_step"), s.failure_step);
  fs::remove_all(out);
}
