// The stability map's classifier (analysis/stability_classify) on
// synthetic tracks: each class (stable, diverged with each check, the body
// kick, capsized, left the tank, timeout, crash) and the order in which they
// are decided. The failures classified are real ones: each health check,
// the runner's integrator wrapping and a caller's own stop are provoked in
// small runs through runScene, the path a stability_map child takes, so a
// reworded message or a new check cannot slip past the classifier.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>

#include "analysis/stability_classify.hpp"
#include "app/runner.hpp"
#include "validation_support.hpp"

using namespace mps2d::stability;

namespace {

// The tank of data/oscillating_tank.ini: inner box [0, 0.7] x [0, 1.0],
// A0 = 0.01 m, T = 1 s.
TankBox tank() { return TankBox{0.0, 0.0, 0.7, 1.0, 0.01, 1.0}; }
Limits limits() { return Limits{90.0, 981.0, 0.158}; }

/// A quiet body at the centre, rolling by amplitude `deg` with period 1 s,
/// sampled every 0.01 s up to t1 (velocities consistent, accelerations
/// far below the kick limit).
std::vector<TrackPoint> quiet(double t1, double deg = 5.0) {
  std::vector<TrackPoint> v;
  const double a = deg * M_PI / 180.0, w = 2.0 * M_PI;
  for (int i = 1; i * 0.01 <= t1 + 1e-12; ++i) {
    const double t = i * 0.01;
    v.push_back({t, 0.35, 0.30, a * std::sin(w * t), 0.0, 0.0, a * w * std::cos(w * t)});
  }
  return v;
}

CaseRecord ran(double sim_time, const std::string& failure, std::vector<TrackPoint> track) {
  CaseRecord r;
  r.have_result = true;
  r.completed = failure.empty() && sim_time >= 3.0;
  r.failure = failure;
  r.sim_time = sim_time;
  r.end_time = 3.0;
  r.track = std::move(track);
  return r;
}

namespace fs = std::filesystem;
using mps2d::FailureCheck;
using mps2d::failureCheckName;

/// A 0.1 m x 0.1 m tank with 60 fluid particles (cheap to step).
const std::string kSmallTank =
    "[domain]\nl0 = 0.01\n[time]\nend_time = 0.05\ndt = 1e-3\n[output]\nsnapshot_interval = 0.05\n"
    "[tank.main]\nwidth = 0.1\nheight = 0.1\n[water.body]\nx = 0\ny = 0\nwidth = 0.1\nheight = 0.06\n";

/// A run stopped by one check, as runScene reports it.
mps2d::RunSummary runToFailure(const mps2d::SceneDescription& d, const std::string& tag,
                               const mps2d::RunControl& ctl = {}) {
  const fs::path out = fs::temp_directory_path() / ("mps2d_classify_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const auto s = mps2d::runScene(d, out, ctl);
  fs::remove_all(out);
  return s;
}

mps2d::SceneDescription smallTank(const std::vector<std::string>& sets) {
  return mps2d::parseScene(kSmallTank, "small_tank.ini", sets);
}
mps2d::SceneDescription provokedStillWater(std::vector<std::string> sets) {
  // The blow-up of tests/test_divergence_checks.cpp: a 0.02 s step.
  sets.insert(sets.end(), {"time.dt=0.02", "time.end_time=0.5"});
  return mps2d::readScene(mps2d::validation::dataPath("still_water.ini"), sets);
}

/// One real failure of every FailureCheck a run can provoke cheaply
/// (output_write needs a failing disk: it is covered by the table test).
std::map<FailureCheck, mps2d::RunSummary> realFailures() {
  std::map<FailureCheck, mps2d::RunSummary> f;
  f[FailureCheck::PressureSolve] = runToFailure(smallTank({"solver.cg_max_iterations=1"}), "cg");
  // After step 1 the water moves at ~g dt: C l0 / u_max is below dt_min.
  f[FailureCheck::DtMin] =
      runToFailure(smallTank({"time.adaptive=true", "time.courant=1e-4", "time.dt_min=9.9e-4"}), "dtmin");
  f[FailureCheck::Courant] = runToFailure(smallTank({"health.max_courant=1e-6"}), "courant");
  f[FailureCheck::EnergyJump] = runToFailure(provokedStillWater({"health.max_courant=0"}), "energy");
  f[FailureCheck::ParticleEscaped] = runToFailure(
      provokedStillWater({"health.max_courant=0", "health.max_energy_gain=0", "solver.collision_overlap=0"}), "escape");
  // A NaN velocity put into the state after step 2: the next step's
  // positions are not finite.
  mps2d::RunControl nan;
  nan.on_step = [](const mps2d::Simulation& sim, const mps2d::StepReport& r) {
    if (r.step != 2) return;
    auto& p = const_cast<mps2d::Simulation&>(sim).particles();  // the fault injected by hand
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.role[i] == mps2d::Role::Fluid) {
        p.vel[i].x() = std::nan("");
        return;
      }
  };
  f[FailureCheck::NonFinite] = runToFailure(smallTank({}), "nan", nan);
  f[FailureCheck::Integrator] = runToFailure(
      mps2d::readScene(mps2d::validation::dataPath("oscillating_tank.ini"),
                       {"domain.l0=0.02", "body.barge.model=equation_of_motion", "body.barge.integrator.scheme=cvode_bdf",
                        "body.barge.integrator.max_steps=1", "time.end_time=0.05"}),
      "cvode");
  // A caller's own stop, as stability_map's on_step throws it.
  mps2d::RunControl stop;
  stop.on_step = [](const mps2d::Simulation&, const mps2d::StepReport& r) {
    if (r.step == 3)
      throw mps2d::SimulationError(FailureCheck::Other, r.time, r.step, "stability_map: stopped, the body capsized");
  };
  f[FailureCheck::Other] = runToFailure(smallTank({}), "other", stop);
  return f;
}

/// The record stability_map's collect reads back from a child's result.txt.
CaseRecord recordOf(const mps2d::RunSummary& s) {
  CaseRecord r = ran(s.sim_time, s.failure, quiet(s.sim_time));
  r.failure_check = s.failure_check ? failureCheckName(*s.failure_check) : "";
  r.failure_time = s.failure_time;
  return r;
}

}  // namespace

TEST(StabilityClassify, StableRunReachesItsEnd) {
  const auto c = classify(ran(3.0, "", quiet(3.0, 5.0)), tank(), limits());
  EXPECT_EQ(c.outcome, Outcome::Stable);
  EXPECT_EQ(std::string(outcomeName(c.outcome)), "stable");
  EXPECT_EQ(c.check, "");
  EXPECT_DOUBLE_EQ(c.end_time, 3.0);
  EXPECT_NEAR(c.max_abs_angle_deg, 5.0, 1e-9);  // the sine's crest t = 0.25 s is sampled
  // Angular acceleration of the roll: a w^2 = 0.0873 * 39.48 = 3.45 rad/s^2, times r.
  EXPECT_NEAR(c.max_accel, 0.158 * 5.0 * M_PI / 180.0 * 4 * M_PI * M_PI, 0.05);
}

TEST(StabilityClassify, EveryCheckIdHasItsOutcome) {
  // Every FailureCheck: the health checks, the integrator and a caller's
  // stop are a divergence; results that could not be written are a crash.
  const std::map<std::string, Outcome> expected = {
      {"non_finite", Outcome::Diverged}, {"energy_jump", Outcome::Diverged},  {"pressure_solve", Outcome::Diverged},
      {"dt_min", Outcome::Diverged},     {"courant", Outcome::Diverged},      {"particle_escaped", Outcome::Diverged},
      {"integrator", Outcome::Diverged}, {"output_write", Outcome::Crash},    {"other", Outcome::Diverged}};
  std::size_t n = 0;
  for (const FailureCheck k : mps2d::kFailureChecks) {
    const std::string id = failureCheckName(k);
    ASSERT_EQ(expected.count(id), 1u) << id << ": a FailureCheck without its expected outcome here";
    FailureCheck back{};
    ASSERT_TRUE(mps2d::failureCheckFromName(id, back)) << id;
    EXPECT_EQ(back, k) << id;
    ASSERT_TRUE(outcomeOfCheck(id).has_value()) << id;
    EXPECT_EQ(*outcomeOfCheck(id), expected.at(id)) << id;
    CaseRecord r = ran(1.0, "a message the classifier does not read", quiet(1.0));
    r.failure_check = id;
    r.failure_time = 0.75;
    const auto c = classify(r, tank(), limits());
    EXPECT_EQ(c.outcome, expected.at(id)) << id;
    EXPECT_EQ(c.check, id);
    EXPECT_DOUBLE_EQ(c.end_time, 0.75);
    ++n;
  }
  EXPECT_EQ(n, expected.size());
  EXPECT_FALSE(outcomeOfCheck("no_such_check").has_value());
}

TEST(StabilityClassify, ClassifiesRealFailuresByTheirCheck) {
  for (const auto& [check, s] : realFailures()) {
    const std::string id = failureCheckName(check);
    SCOPED_TRACE(id + ": " + s.failure);
    std::printf("  %s (step %ld, t = %.6g s): %.160s\n", id.c_str(), s.failure_step, s.failure_time, s.failure.c_str());
    ASSERT_FALSE(s.completed);
    ASSERT_TRUE(s.failure_check.has_value());
    EXPECT_EQ(failureCheckName(*s.failure_check), id);
    EXPECT_GE(s.failure_step, 1);
    const auto c = classify(recordOf(s), tank(), limits());
    EXPECT_EQ(c.outcome, Outcome::Diverged);
    EXPECT_EQ(c.check, id);
    EXPECT_EQ(c.detail, s.failure);
    EXPECT_DOUBLE_EQ(c.end_time, s.failure_time);
    // The fallback for results written before the failure record: the
    // message's wording still names the same check and time (to the 6
    // digits the message prints).
    const Diagnostic d = parseDiagnostic(s.failure);
    EXPECT_EQ(d.check, id);
    if (check != FailureCheck::Other) {
      EXPECT_NEAR(d.time, s.failure_time, 1e-5 * std::max(1.0, s.failure_time));
    }
  }
}

TEST(StabilityClassify, OldResultsFallBackToTheMessage) {
  // A result.txt without failure_check: the message's time and wording.
  const std::string m = "something unexpected";
  const auto c = classify(ran(1.0, m, quiet(1.0)), tank(), limits());
  EXPECT_EQ(c.outcome, Outcome::Diverged);
  EXPECT_EQ(c.check, "other");
  EXPECT_DOUBLE_EQ(c.end_time, 1.0);  // no time in the message: where the run stopped
}

TEST(StabilityClassify, Capsize) {
  auto track = quiet(1.0);
  // Rolls over at 200 deg/s from t = 1.01 s: 88, 90 (not beyond), 92 deg.
  for (int i = 0; i < 3; ++i) {
    const double deg = 88.0 + 2.0 * i;
    track.push_back({1.01 + 0.01 * i, 0.35, 0.30, -deg * M_PI / 180.0, 0, 0, -200.0 * M_PI / 180.0});
  }
  track.back().omega = track[track.size() - 2].omega;  // steady roll rate: no kick
  track[track.size() - 3].omega = track.back().omega;
  const auto c = classify(ran(1.03, "stability_map: stopped, the body capsized", track), tank(), limits());
  EXPECT_EQ(c.outcome, Outcome::Capsized);
  EXPECT_EQ(c.check, "capsize");
  EXPECT_DOUBLE_EQ(c.end_time, 1.03);
  EXPECT_NEAR(c.max_abs_angle_deg, 92.0, 1e-9);
  // A lower limit catches it earlier.
  Limits lim = limits();
  lim.capsize_deg = 85.0;
  EXPECT_DOUBLE_EQ(classify(ran(1.03, "x", track), tank(), lim).end_time, 1.01);
}

TEST(StabilityClassify, LeftTheMovingTank) {
  // x = 0.705: outside the tank at rest (x1 = 0.7), inside at t = 0.25 s
  // (offset +0.01 m), outside at t = 0.75 s (offset -0.01 m).
  const TankBox box = tank();
  EXPECT_NEAR(box.offset(0.25), 0.01, 1e-15);
  EXPECT_FALSE(physicalEvent({0.25, 0.705, 0.5, 0, 0, 0, 0}, box, limits()).has_value());
  const auto ev = physicalEvent({0.75, 0.705, 0.5, 0, 0, 0, 0}, box, limits());
  ASSERT_TRUE(ev.has_value());
  EXPECT_EQ(ev->outcome, Outcome::LeftTank);
  EXPECT_EQ(ev->check, "centre_outside_tank");
  // Above the open top.
  EXPECT_TRUE(physicalEvent({0.5, 0.35, 1.01, 0, 0, 0, 0}, box, limits()).has_value());
  // A non-finite centre is the non-finite check's, not a physical event.
  EXPECT_FALSE(physicalEvent({0.5, NAN, NAN, NAN, 0, 0, 0}, box, limits()).has_value());
  auto track = quiet(0.74);
  track.push_back({0.75, 0.705, 0.5, 0, 0, 0, 0});
  const auto c = classify(ran(0.75, "stability_map: stopped, the body left the tank", track), box, limits());
  EXPECT_EQ(c.outcome, Outcome::LeftTank);
  EXPECT_DOUBLE_EQ(c.end_time, 0.75);
}

TEST(StabilityClassify, KickBeforeAPhysicalEventIsADivergence) {
  // The body at rest, then 3 m/s upwards in one 0.01 s step (300 m/s^2 =
  // 30.6 g) and thrown over: a kick at 0.51 s, the capsize after it.
  auto track = quiet(0.5, 0.0);
  track.push_back({0.51, 0.35, 0.33, 0.0, 0.0, 3.0, 0.0});
  track.push_back({0.52, 0.35, 0.36, 95 * M_PI / 180.0, 0.0, 3.0, 0.0});
  Limits lim = limits();
  lim.kick_accel = 10 * 9.81;
  EXPECT_NEAR(accelerationBetween(track[track.size() - 3], track[track.size() - 2], lim.radius), 300.0, 1e-6);
  const auto c = classify(ran(0.52, "stability_map: stopped", track), tank(), lim);
  EXPECT_EQ(c.outcome, Outcome::Diverged);
  EXPECT_EQ(c.check, "body_kick");
  EXPECT_DOUBLE_EQ(c.end_time, 0.51);
  EXPECT_NEAR(c.max_abs_angle_deg, 0.0, 1e-12);  // up to the kick
  // With the default 100 g limit the same jump is no kick: the capsize counts.
  const auto d = classify(ran(0.52, "stability_map: stopped", track), tank(), limits());
  EXPECT_EQ(d.outcome, Outcome::Capsized);
  EXPECT_DOUBLE_EQ(d.end_time, 0.52);
  // The angular part: 100 rad/s^2 at r = 0.158 m is 15.8 m/s^2.
  EXPECT_NEAR(accelerationBetween({0, 0, 0, 0, 0, 0, 0}, {0.1, 0, 0, 0, 0, 0, 10.0}, 0.158), 15.8, 1e-9);
  // A kick that hides in a run a health check stops later is still the kick.
  CaseRecord late = ran(0.9, "the run's message", track);
  late.failure_check = failureCheckName(FailureCheck::NonFinite);
  late.failure_time = 0.9;
  const auto e = classify(late, tank(), lim);
  EXPECT_EQ(e.check, "body_kick");
}

TEST(StabilityClassify, TimeoutAndCrashComeFirst) {
  CaseRecord r = ran(0.0, "", quiet(2.0));
  r.have_result = false;
  r.end = ProcessEnd::TimedOut;
  r.time_limit_s = 300;
  auto c = classify(r, tank(), limits());
  EXPECT_EQ(c.outcome, Outcome::Timeout);
  EXPECT_EQ(std::string(outcomeName(c.outcome)), "timeout");
  EXPECT_EQ(c.check, "wall_time_limit");
  EXPECT_DOUBLE_EQ(c.end_time, 2.0);  // the last step the track recorded
  EXPECT_NE(c.detail.find("300 s"), std::string::npos);

  // Even over a physical end in the track: the process outcome is reported.
  r.track.push_back({2.01, 0.35, 0.3, 2.0, 0, 0, 0});
  EXPECT_EQ(classify(r, tank(), limits()).outcome, Outcome::Timeout);

  r.end = ProcessEnd::Signaled;
  r.signal = 11;
  c = classify(r, tank(), limits());
  EXPECT_EQ(c.outcome, Outcome::Crash);
  EXPECT_EQ(c.check, "signal_11");
  EXPECT_DOUBLE_EQ(c.end_time, 2.01);

  r = ran(1.0, "", {});
  r.end = ProcessEnd::Exited;
  r.exit_code = 1;
  c = classify(r, tank(), limits());
  EXPECT_EQ(c.outcome, Outcome::Crash);
  EXPECT_EQ(c.check, "exit_1");
  EXPECT_TRUE(std::isnan(c.end_time));  // no track
  EXPECT_TRUE(std::isnan(c.max_abs_angle_deg));

  r.exit_code = 0;
  r.have_result = false;
  EXPECT_EQ(classify(r, tank(), limits()).check, "no_result");

  // A result that neither completed nor says why.
  r = ran(1.5, "", quiet(1.5));
  c = classify(r, tank(), limits());
  EXPECT_EQ(c.outcome, Outcome::Crash);
  EXPECT_EQ(c.check, "incomplete");
  EXPECT_DOUBLE_EQ(c.end_time, 1.5);
}
