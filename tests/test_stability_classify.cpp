// The stability map's classifier (analysis/stability_classify) on
// synthetic records: each class (stable, diverged with each check, the body
// kick, capsized, left the tank, timeout, crash), the order in which they
// are decided, and the parsing of the runs' own diagnostics (the messages
// below are those core/simulation.cpp and app/runner.cpp write).
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/stability_classify.hpp"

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

TEST(StabilityClassify, ParsesEachHealthCheck) {
  struct Case {
    const char* message;
    const char* check;
    double t;
  } cases[] = {
      {"at t = 1.25 s (step 300, dt = 0.001 s): particle 17 (fluid) has a non-finite position, velocity or pressure",
       "non_finite", 1.25},
      {"at t = 0.5 s (step 40, dt = 0.002 s): the fluid gained 3.2 J/m of mechanical energy in one step beyond what "
       "gravity and the moving walls can supply, 12 times its allowance (kinetic energy before the step 0.1 J/m; limit "
       "health.max_energy_gain = 10): the pressure solve is feeding the flow; reduce time.dt",
       "energy_jump", 0.5},
      {"at t = 2 s (step 900, dt = 0.001 s): the pressure solve (eq 9) did not converge: relative residual 0.1 after "
       "2000 CG iterations on 500 unknowns (solver.cg_tolerance = 1e-08, solver.cg_max_iterations = 2000)",
       "pressure_solve", 2.0},
      {"at t = 0.964363 s (step 103, dt = 0.00824144 s): the fastest fluid particle moved 1.2783 l0 in one step "
       "(speed 3.10214 m/s, limit health.max_courant = 1): the step no longer resolves the flow; reduce time.dt or use "
       "time.adaptive = true",
       "courant", 0.964363},
      {"at t = 0.75 s (step 80): the Courant time step 1e-08 s fell below time.dt_min = 1e-07 s (maximum speed 40 m/s): "
       "the flow is blowing up",
       "dt_min", 0.75},
      {"at t = 1.5 s (step 200, dt = 0.001 s): particle 3 (fluid) escaped the domain at (0.9, 0.2) m, outside [-0.1, "
       "0.8] x [-0.1, 1.1] m, with speed 5 m/s",
       "particle_escaped", 1.5},
      {"at t = 1.75 s (step 412): CVODE: CVode failed at t = 1.7 with flag -4 (CV_CONV_FAILURE)", "integrator", 1.75},
      {"something unexpected", "other", NAN},
  };
  for (const auto& k : cases) {
    const Diagnostic d = parseDiagnostic(k.message);
    EXPECT_EQ(d.check, k.check) << k.message;
    if (std::isnan(k.t))
      EXPECT_TRUE(std::isnan(d.time));
    else
      EXPECT_DOUBLE_EQ(d.time, k.t) << k.message;
    const auto c = classify(ran(std::isnan(k.t) ? 1.0 : k.t, k.message, quiet(std::isnan(k.t) ? 1.0 : k.t)), tank(),
                            limits());
    EXPECT_EQ(c.outcome, Outcome::Diverged);
    EXPECT_EQ(c.check, k.check);
    EXPECT_EQ(c.detail, k.message);
    EXPECT_DOUBLE_EQ(c.end_time, std::isnan(k.t) ? 1.0 : k.t);  // no time in the message: where the run stopped
  }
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
  const auto e = classify(ran(0.9, "at t = 0.9 s (step 90, dt = 0.01 s): particle 3 (fluid) has a non-finite "
                                   "position, velocity or pressure",
                              track),
                          tank(), lim);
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
