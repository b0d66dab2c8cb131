// Output times never cut a step short (core/simulation.hpp, TimeSettings):
// the interval to the next output time is spread over whole steps of at
// least half the nominal step, and output times are landed on exactly.
// Reference for "abnormal": the pressure equation's source scales as 1/dt^2
// (eq 9), so before this a snapshot written after a 1e-7 s step recorded wall
// pressures of hundreds of rho g H and zeros under water.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numeric>
#include <unistd.h>

#include "app/runner.hpp"
#include "app/scene.hpp"
#include "h5_support.hpp"
#include "test_support.hpp"
#include "validation_support.hpp"

using namespace mps2d;
namespace fs = std::filesystem;

namespace {

// Output time k of an interval as the runner computes it (the decimal of
// k * interval to 15 digits, read back: core/simulation.hpp).
double decimalTime(long k, double interval) { return mps2d::decimalTime(double(k) * interval); }

fs::path freshDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("mps2d_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

// A dam break with a 0.6 m x 0.3 m column in a 1.61 m x 0.6 m tank at
// l0 = 0.01 m, Courant step, snapshots every 2.5 ms: the case that failed at
// t = 0.168 s when snapshot times were hit by slivers of steps.
const char* kFineSnapshotDamBreak = R"(
[domain]
l0 = 0.01
[time]
end_time = 0.6
dt = 1e-3
adaptive = true
courant = 0.2
[output]
snapshot_interval = 0.0025
stem = db
[tank.main]
width = 1.61
height = 0.6
[water.column]
x = 0
y = 0
width = 0.6
height = 0.3
)";

struct StepStats {
  std::vector<double> dt_ratio;                 // dt / dt_nominal per step
  std::vector<double> snap_pmax, other_pmax;    // largest wall pressure / (rho g H)
  std::vector<double> snap_zero, other_zero;    // fraction of submerged downstream-wall particles at P = 0
};

}  // namespace

TEST(TimeStepping, FineSnapshotIntervalDamBreakRunsToTheEndWithoutShortSteps) {
  const auto d = parseScene(kFineSnapshotDamBreak, "fine_snapshots.ini");
  const double rho = 1000.0, g = 9.81, H = 0.3;
  StepStats st;
  RunControl ctl;
  ctl.on_step = [&](const Simulation& sim, const StepReport& r) {
    st.dt_ratio.push_back(r.dt / r.dt_nominal);
    const auto& p = sim.particles();
    double pmax = 0.0;
    int submerged = 0, zero = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.kind[i] != Kind::Wall) continue;
      pmax = std::max(pmax, p.pressure[i]);
      // The downstream wall below 5 cm: under water once the surge arrives.
      if (p.pos[i].x() > 1.605 && p.pos[i].y() < 0.05 && sim.time() > 0.45) {
        ++submerged;
        zero += p.pressure[i] == 0.0;
      }
    }
    const bool snap = r.time == decimalTime(std::lround(r.time / 0.0025), 0.0025);
    (snap ? st.snap_pmax : st.other_pmax).push_back(pmax / (rho * g * H));
    if (submerged) (snap ? st.snap_zero : st.other_zero).push_back(double(zero) / submerged);
  };
  const fs::path out = freshDir("fine_snapshots");
  const auto s = runScene(d, out, ctl);
  ASSERT_TRUE(s.completed) << s.failure;
  EXPECT_EQ(s.sim_time, 0.6);  // exactly, not 0.59999999999
  // Every step is within [1/2, 1] of its nominal (Courant) step.
  const auto [lo, hi] = std::minmax_element(st.dt_ratio.begin(), st.dt_ratio.end());
  std::printf("  %zu steps, dt / dt_nominal in [%.3f, %.3f]\n", st.dt_ratio.size(), *lo, *hi);
  EXPECT_GE(*lo, 0.5);
  EXPECT_LE(*hi, 1.0 + 1e-9);
  // Snapshot steps are ordinary steps: their pressure is distributed like
  // the others'. Largest wall pressure: the snapshot steps' median within
  // 20 % of the other steps', and their maximum not above the others'
  // maximum by more than 50 % (sliver steps gave 100x).
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  ASSERT_GE(st.snap_pmax.size(), 100u);
  const double m_snap = median(st.snap_pmax), m_other = median(st.other_pmax);
  const double x_snap = *std::max_element(st.snap_pmax.begin(), st.snap_pmax.end());
  const double x_other = *std::max_element(st.other_pmax.begin(), st.other_pmax.end());
  std::printf("  wall pressure / rho g H: median %.3f (snapshot steps) vs %.3f (others), max %.3f vs %.3f\n", m_snap,
              m_other, x_snap, x_other);
  EXPECT_NEAR(m_snap / m_other, 1.0, 0.2);
  EXPECT_LT(x_snap, 1.5 * x_other);
  // Under water at the downstream wall (after the surge arrives near
  // t sqrt(g/H) = 2.6), pressure does not fall to zero at snapshot steps
  // more often than at other steps.
  auto mean = [](const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / double(v.size()); };
  ASSERT_FALSE(st.snap_zero.empty());
  std::printf("  submerged downstream-wall particles at P = 0: %.3f (snapshot steps) vs %.3f (others)\n",
              mean(st.snap_zero), mean(st.other_zero));
  EXPECT_LE(mean(st.snap_zero), mean(st.other_zero) + 0.1);
  fs::remove_all(out);
}

TEST(TimeStepping, OutputTimesAreExactAndTheEndTimeIsReached) {
  // A fixed step that does not divide the snapshot interval: 0.03 s with
  // dt = 1e-3 ... and an end time that is not a multiple of the interval.
  auto d = readScene(validation::dataPath("still_water.ini"),
                     {"time.end_time=0.1", "output.snapshot_interval=0.0125", "time.dt=0.004", "output.stem=sw"});
  const fs::path out = freshDir("exact_times");
  std::vector<double> dts;
  RunControl ctl;
  ctl.on_step = [&](const Simulation&, const StepReport& r) { dts.push_back(r.dt); };
  const auto s = runScene(d, out, ctl);
  ASSERT_TRUE(s.completed) << s.failure;
  EXPECT_EQ(s.sim_time, 0.1);
  // 0.0125 s with a 4 ms nominal step: 4 steps of 3.125 ms per interval.
  EXPECT_EQ(dts.size(), 32u);
  for (double dt : dts) EXPECT_NEAR(dt, 0.003125, 1e-15);
  const auto names = h5test::snapshotNames(out / "sw.h5");
  ASSERT_EQ(names.size(), 9u);  // t = 0 and 8 intervals (the last one is the end time)
  for (std::size_t k = 0; k < names.size(); ++k)
    EXPECT_EQ(h5test::doubleAttribute(out / "sw.h5", "/snapshots/" + names[k], "time"), decimalTime(long(k), 0.0125))
        << "snapshot " << k;
  fs::remove_all(out);
}

TEST(TimeStepping, StepLandsOnTheTargetInEqualSteps) {
  auto d = readScene(validation::dataPath("still_water.ini"), {"time.dt=0.001"});
  auto b = buildScene(d);
  Simulation& sim = *b.sim;
  // 2.5 nominal steps to go: three steps of 0.8333 ms, the last one exactly
  // on the target.
  std::vector<double> dts;
  while (sim.time() < 0.0025) dts.push_back(sim.step(0.0025).dt);
  ASSERT_EQ(dts.size(), 3u);
  for (double dt : dts) EXPECT_NEAR(dt, 0.0025 / 3.0, 1e-15);
  EXPECT_EQ(sim.time(), 0.0025);
  // The fixed step's grid starts again from that target off it, so a
  // target on the new grid (4 steps on) is reached in whole steps of dt.
  dts.clear();
  while (sim.time() < 0.0065) dts.push_back(sim.step(0.0065).dt);
  ASSERT_EQ(dts.size(), 4u);
  for (double dt : dts) EXPECT_EQ(dt, 0.001);
  EXPECT_EQ(sim.time(), 0.0065);
  // No target: the nominal step.
  EXPECT_EQ(sim.step().dt, 0.001);
}

// A fixed step takes exactly time.dt while the targets are on its grid, so
// the output and end times are not part of the run. Before, the interval to
// each target was spread as remaining / n, which is not exactly dt, and two
// runs differing only in output.snapshot_interval took steps differing in
// their last bits (the held barge's mean force moved by 0.2 %).
TEST(TimeStepping, FixedStepRunIsTheSameWhateverItsOutputTimes) {
  auto run = [](const std::vector<double>& targets, int free_steps) {
    auto d = readScene(validation::dataPath("oscillating_tank.ini"), {"domain.l0=0.02", "time.dt=0.001"});
    auto b = buildScene(d);
    Simulation& sim = *b.sim;
    std::vector<double> dts;
    for (double t : targets)
      while (sim.time() < t) dts.push_back(sim.step(t).dt);
    for (int k = 0; k < free_steps; ++k) dts.push_back(sim.step().dt);
    return std::make_pair(dts, sim.particles().pos);
  };
  // 60 steps to t = 0.06 s: snapshots every 10 ms, every 7 ms and 25 ms
  // (on the grid), and no target at all.
  const auto a = run({0.01, 0.02, 0.03, 0.04, 0.05, 0.06}, 0);
  const auto b = run({0.007, 0.014, 0.021, 0.025, 0.05, 0.06}, 0);
  const auto c = run({}, 60);
  ASSERT_EQ(a.first.size(), 60u);
  ASSERT_EQ(b.first.size(), 60u);
  for (std::size_t k = 0; k < 60; ++k) {
    EXPECT_EQ(a.first[k], 0.001) << "step " << k;
    EXPECT_EQ(b.first[k], 0.001) << "step " << k;
  }
  for (std::size_t i = 0; i < a.second.size(); ++i) {
    ASSERT_EQ(a.second[i].x(), c.second[i].x()) << "particle " << i;
    ASSERT_EQ(a.second[i].y(), c.second[i].y()) << "particle " << i;
    ASSERT_EQ(b.second[i].x(), c.second[i].x()) << "particle " << i;
    ASSERT_EQ(b.second[i].y(), c.second[i].y()) << "particle " << i;
  }
}

// The same through the runner, as a user sees it: the oscillating tank to
// 0.042 s with snapshots every 7 ms, every 21 ms and none ends in the same
// state to the bit, and every step is time.dt.
TEST(TimeStepping, RunsDifferingOnlyInTheirSnapshotIntervalEndAlike) {
  auto run = [](const std::string& interval) {
    auto d = readScene(validation::dataPath("oscillating_tank.ini"),
                       {"domain.l0=0.02", "time.dt=0.001", "time.end_time=0.042", "output.snapshot_interval=" + interval,
                        "output.stem=tank"});
    const fs::path out = freshDir("interval_" + interval);
    std::vector<Vec2> pos;
    std::size_t steps = 0, off_dt = 0;
    RunControl ctl;
    ctl.on_step = [&](const Simulation& sim, const StepReport& r) {
      ++steps;
      off_dt += r.dt != 0.001;
      pos = sim.particles().pos;
    };
    const auto s = runScene(d, out, ctl);
    EXPECT_TRUE(s.completed) << s.failure;
    EXPECT_EQ(s.sim_time, 0.042);
    EXPECT_EQ(steps, 42u) << "interval " << interval;
    EXPECT_EQ(off_dt, 0u) << "interval " << interval;
    fs::remove_all(out);
    return pos;
  };
  const auto a = run("0.007"), b = run("0.021"), c = run("0");
  ASSERT_EQ(a.size(), c.size());
  ASSERT_EQ(b.size(), c.size());
  for (std::size_t i = 0; i < c.size(); ++i) {
    ASSERT_TRUE(a[i] == c[i]) << "particle " << i;
    ASSERT_TRUE(b[i] == c[i]) << "particle " << i;
  }
}

// An interval given to more digits than the output times keep is its
// 15-digit decimal from the first snapshot on: 0.09999999999999999 s gives
// snapshots at 0.1 and 0.2 s in whole steps, not a first one 1e-17 s short
// followed by a 1e-17 s step.
TEST(TimeStepping, IntervalBeyondFifteenDigitsGivesWholeSteps) {
  auto d = readScene(validation::dataPath("still_water.ini"),
                     {"domain.l0=0.02", "time.dt=0.001", "time.end_time=0.2",
                      "output.snapshot_interval=0.09999999999999999", "output.stem=sw"});
  const fs::path out = freshDir("long_interval");
  double shortest = 1.0;
  RunControl ctl;
  ctl.on_step = [&](const Simulation&, const StepReport& r) { shortest = std::min(shortest, r.dt); };
  const auto s = runScene(d, out, ctl);
  ASSERT_TRUE(s.completed) << s.failure;
  EXPECT_EQ(s.steps, 200);
  EXPECT_EQ(shortest, 0.001);
  const auto names = h5test::snapshotNames(out / "sw.h5");
  ASSERT_EQ(names.size(), 3u);
  EXPECT_EQ(h5test::doubleAttribute(out / "sw.h5", "/snapshots/" + names[1], "time"), 0.1);
  EXPECT_EQ(h5test::doubleAttribute(out / "sw.h5", "/snapshots/" + names[2], "time"), 0.2);
  fs::remove_all(out);
}

// Time never goes back: a spread step leaves the grid, and the grid then
// starts again at the time reached (here a free step after two of the three
// spread steps to 2.5 ms).
TEST(TimeStepping, FreeStepAfterASpreadStepGoesOnFromThere) {
  auto d = readScene(validation::dataPath("still_water.ini"), {"time.dt=0.001"});
  auto b = buildScene(d);
  Simulation& sim = *b.sim;
  sim.step(0.0025);
  sim.step(0.0025);
  const double t = sim.time();
  EXPECT_NEAR(t, 0.0025 * 2.0 / 3.0, 1e-15);
  EXPECT_EQ(sim.step().dt, 0.001);
  EXPECT_NEAR(sim.time(), t + 0.001, 1e-15);
  EXPECT_GT(sim.time(), t);
}

namespace {
// Still water (l0 = 0.01 m) with the seed's barge as an equation-of-motion
// body launched sideways at 4 m/s: its hull particles (Role::Boundary and
// Dummy) are the fastest particles of the scene at the first step, the water
// is at rest.
SceneDescription fastHullScene(const std::vector<std::string>& extra) {
  const std::string text = mps2d::testing::readBytes(validation::dataPath("still_water.ini")) +
                           "\n[body.barge]\nmodel = equation_of_motion\nx = 0.35\ny = 0.30\nwidth = 0.3\n"
                           "height = 0.1\ndensity = 500\nvx = 4\n";
  std::vector<std::string> sets{"time.end_time=0.002", "output.snapshot_interval=0", "output.stem=hull"};
  sets.insert(sets.end(), extra.begin(), extra.end());
  return parseScene(text, "still_water.ini + fast barge", sets);
}
}  // namespace

// The Courant step counts the hull: dt = C l0 / u_max with u_max the hull's
// 4 m/s, 0.2 * 0.01 / 4 = 5e-4 s at the first step (the water is at rest;
// counting only fluid particles gave the largest step, 1e-3 s). Tolerance
// 1e-12 relative (one division).
TEST(TimeStepping, CourantStepCountsAMovingHull) {
  auto d = fastHullScene({"time.adaptive=true", "time.courant=0.2", "time.dt=1e-3"});
  const fs::path out = freshDir("hull_courant");
  std::vector<double> nominal;
  RunControl ctl;
  ctl.on_step = [&](const Simulation&, const StepReport& r) { nominal.push_back(r.dt_nominal); };
  const auto s = runScene(d, out, ctl);
  ASSERT_TRUE(s.completed) << s.failure;
  ASSERT_FALSE(nominal.empty());
  EXPECT_NEAR(nominal.front(), 0.2 * 0.01 / 4.0, 1e-12 * 5e-4);
  EXPECT_TRUE(s.courant_warning.empty()) << "the adaptive step obeys the condition: " << s.courant_warning;
  fs::remove_all(out);
}

// A fixed step is not changed, but a run whose fastest particle crosses more
// than time.courant l0 per step says so: dt = 1e-3 s with the hull at about
// 4 m/s is 0.4 l0 per step, above C = 0.2 (the hull slows by well under
// 10 % in two steps, so the largest is above 0.36; the water it strikes may
// move faster still, measured 0.51 l0). Still water alone gives no warning.
TEST(TimeStepping, FixedStepWarnsWhenTheCourantConditionIsExceeded) {
  auto d = fastHullScene({"time.courant=0.2", "time.dt=1e-3"});
  const fs::path out = freshDir("hull_fixed");
  const auto s = runScene(d, out, RunControl{});
  ASSERT_TRUE(s.completed) << s.failure;
  std::printf("[measured] fixed step, fast hull: largest u_max dt / l0 = %.4f\n", s.fixed_step_courant);
  EXPECT_GT(s.fixed_step_courant, 0.36);
  EXPECT_NE(s.courant_warning.find("time.courant = 0.2"), std::string::npos) << s.courant_warning;
  fs::remove_all(out);
  auto still = readScene(validation::dataPath("still_water.ini"), {"time.end_time=0.01", "output.stem=sw"});
  const auto q = runScene(still, out, RunControl{});
  ASSERT_TRUE(q.completed) << q.failure;
  EXPECT_TRUE(q.courant_warning.empty()) << q.courant_warning;
  EXPECT_LT(q.fixed_step_courant, 0.2);
  fs::remove_all(out);
}
