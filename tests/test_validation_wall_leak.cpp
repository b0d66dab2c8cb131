// The oscillating tank of data/oscillating_tank.ini (seed section 3.1) shaken
// at its sloshing resonance five times harder than the seed (A0 = 0.05 m in
// place of 0.01 m), at l0 = 0.02 m.
//
// References:
//  - Linear sloshing theory: the first mode of a tank of width B and depth h,
//    k = pi / B, omega_1^2 = g k tanh(k h), T_1 = 2 pi / omega_1 = 1.013 s
//    for B = 0.7 m, h = 0.3 m; forcing at T_1 is resonant, and at this
//    amplitude the sloshing is violent (run-up jets, the barge rolling by
//    tens of degrees, fluid speeds of 3-4 m/s, ten times the tank's).
//  - What a wall is: no fluid particle may cross it. A fluid particle whose
//    centre lies beyond the line of the wall particles' centres (half a
//    spacing behind the inner face; the tank's frame moves by eq 24) while it
//    has never risen above the line of the walls' top particles has passed
//    through the wall. One that rose above the top may have gone over it
//    (the tank is open) and fall outside: that is not a crossing.
//
// A run of this case at l0 = 0.01 m stopped with "particle 3352 (fluid)
// escaped the domain at (-0.562, -0.588) m ... with speed 5.99 m/s", which
// reads as a particle leaving through the tank's bottom corner. It is not:
// that particle was thrown up by a run-up jet at the right wall (3.9 m/s
// upward, t = 2.40 s), flew across the tank to 1.16 m (the walls end at
// 1.0 m), passed over the left wall's top at t = 2.64 s and fell outside the
// tank to the escape box's lower left corner, 0.5 m beyond the tank. The
// escape message now names where the particle first left the box of the
// start positions and of the walls' reach ("above its top"); the second test checks that on a tank
// low enough for the coarse run to splash over its top within seconds.
//
// About 30 s of CPU at one thread for the seven runs.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <unordered_set>
#include <vector>

#include "core/wall_motion.hpp"
#include "validation_support.hpp"

using namespace mps2d;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kL0 = 0.02, kB = 0.7, kDepth = 0.3, kG = 9.81, kA = 0.05;

double firstModePeriod() {
  const double k = kPi / kB;
  return 2.0 * kPi / std::sqrt(kG * k * std::tanh(k * kDepth));
}

struct ShakeResult {
  bool completed = false;
  std::string error;           ///< the SimulationError's message when the run stopped
  double end_time = 0.0;       ///< time reached
  double max_speed = 0.0;      ///< of any fluid-role particle [m/s]
  double deepest = -1e9;       ///< furthest any not-yet-over-the-top particle got past an inner face [m]
  std::size_t crossings = 0;   ///< particles that passed through a wall
  std::size_t over_top = 0;    ///< particles that rose above the walls' top
  std::string first_crossing;  ///< where and when the first one did
};

ShakeResult shake(const std::vector<std::string>& extra, double duration, double height = 1.0) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  std::vector<std::string> sets = {"domain.l0=0.02", "tank.main.period=" + std::to_string(firstModePeriod()),
                                   "tank.main.amplitude=" + std::to_string(kA),
                                   "tank.main.height=" + std::to_string(height),
                                   "time.end_time=" + std::to_string(duration)};
  sets.insert(sets.end(), extra.begin(), extra.end());
  auto d = readScene(validation::dataPath("oscillating_tank.ini"), sets);
  auto b = buildScene(d);
  Simulation& sim = *b.sim;
  const auto* drive = dynamic_cast<const SinusoidalMotion*>(sim.drivers().at(0).get());
  if (!drive) throw std::logic_error("the tank has no sinusoidal driver");
  const double top = height - 0.5 * kL0;  // centre line of the walls' top particles
  ShakeResult r;
  std::unordered_set<std::int64_t> rose, crossed;
  try {
    while (sim.time() < duration - 1e-9) {
      const StepReport rep = sim.step(duration);
      r.max_speed = std::max(r.max_speed, rep.max_speed);
      const Particles& p = sim.particles();
      const double xo = drive->displacement(sim.time());
      for (std::size_t i = 0; i < p.size(); ++i) {
        if (p.role[i] != Role::Fluid) continue;
        const Vec2& x = p.pos[i];
        if (x.y() > top) {
          if (rose.insert(p.id[i]).second) ++r.over_top;
          continue;
        }
        if (rose.count(p.id[i])) continue;
        const double past = std::max({xo - x.x(), x.x() - (xo + kB), -x.y()});  // beyond the nearest inner face
        r.deepest = std::max(r.deepest, past);
        if (past > 0.5 * kL0 && crossed.insert(p.id[i]).second && r.crossings++ == 0)
          r.first_crossing = "particle " + std::to_string(p.id[i]) + " at t = " + std::to_string(sim.time()) +
                             " s, (" + std::to_string((x.x() - xo) / kL0) + ", " + std::to_string(x.y() / kL0) +
                             ") l0 in the tank's frame";
      }
    }
    r.completed = true;
  } catch (const SimulationError& e) {
    r.error = e.what();
  }
  r.end_time = sim.time();
  omp_set_num_threads(saved);
  return r;
}

void report(const std::string& what, const ShakeResult& r) {
  std::cout << "[measured] " << what << ": reached t = " << r.end_time << " s, max fluid speed " << r.max_speed
            << " m/s, deepest past an inner face " << r.deepest / kL0 << " l0, " << r.crossings
            << " particles through a wall, " << r.over_top << " above the walls' top"
            << (r.error.empty() ? "" : "; stopped: " + r.error) << "\n";
}

void expectHeld(const std::vector<std::string>& extra, const std::string& what) {
  const ShakeResult r = shake(extra, 6.0);
  report(what, r);
  EXPECT_TRUE(r.completed) << r.error;
  EXPECT_EQ(r.crossings, 0u) << "first: " << r.first_crossing;
  EXPECT_LT(r.deepest, 0.5 * kL0);
  EXPECT_GT(r.max_speed, 2.0) << "the sloshing is not violent: the test does not test the walls";
}

TEST(WallLeak, ResonantPeriodFromLinearTheory) { EXPECT_NEAR(firstModePeriod(), 1.0134, 1e-4); }

// Fixed steps (the scene's dt = 1e-3 s and a 3 times longer one, 0.6 l0 per
// step at 4 m/s) and the Courant step at C = 0.7 and 0.5, for both body
// models. (At dt = 4e-3 s a droplet thrown over the top falls outside the
// tank at 5 m/s and the Courant check, health.max_courant, stops the run, as
// it should with a fixed step.)
TEST(WallLeak, ShakenTankHoldsPassiveSolid) { expectHeld({"body.barge.model=passive_solid"}, "passive_solid, dt 1e-3"); }

TEST(WallLeak, ShakenTankHoldsEquationOfMotion) {
  expectHeld({"body.barge.model=equation_of_motion"}, "equation_of_motion, dt 1e-3");
}

TEST(WallLeak, ShakenTankHoldsAtLongSteps) {
  expectHeld({"body.barge.model=passive_solid", "time.dt=0.003"}, "passive_solid, dt 3e-3");
  expectHeld({"body.barge.model=passive_solid", "time.adaptive=true", "time.dt=0.01", "time.courant=0.7"},
             "passive_solid, Courant 0.7");
  expectHeld({"body.barge.model=equation_of_motion", "time.adaptive=true", "time.dt=0.01", "time.courant=0.5"},
             "equation_of_motion, Courant 0.5");
}

// A tank 0.5 m high (0.2 m of freeboard): the jets go over its top within
// 1.5 s and a particle falls outside to the escape box. The run stops, as it
// must, and the message says the particle left over the top, not through a
// wall; none passed through one.
TEST(WallLeak, SplashOverTheTopIsReportedAsSuch) {
  const ShakeResult r = shake({"body.barge.model=passive_solid"}, 4.0, 0.5);
  report("tank 0.5 m high", r);
  ASSERT_FALSE(r.completed) << "no particle left the low tank: the test does not test the message";
  EXPECT_GT(r.over_top, 0u);
  EXPECT_EQ(r.crossings, 0u) << "first: " << r.first_crossing;
  EXPECT_NE(r.error.find("escaped the domain"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("first left the box of the start positions and of every place the walls"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("above its top"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("over the walls (a splash), not through them"), std::string::npos) << r.error;
}

}  // namespace
