// The floating breakwater of the seed's section 3.2 in a coarse flume, for
// both body models and both holds: the shipped data/flume_breakwater.ini at
// l0 = 0.04 m (depth 0.84 m, a whole number of spacings), shortened to a
// 6 m flume with the body at 2.5 m so that the waves reach it within the
// few seconds a ctest can afford (the shipped scene: 12 m, body at 5 m; the
// absorber, one wavelength long, then starts at 3.5 m, 0.76 m behind the
// body; the gauges keep their places relative to the body, 1 m in front and
// behind).
// Every other key is the shipped scene's: the same body, the same
// 0.04 m of extra draft held by the arm or the lines, the same paddle.
//
// What is checked, and why the bounds:
// - The breakwater moves: roll amplitude (half the range of theta over
//   [4, 5.5] s, after the ramp of 2 T = 2.6 s and the front's run to 2.5 m at
//   the group velocity 1.1 m/s) above 0.01 rad and above 5 times the largest
//   roll before the waves arrive (t < 1.0 s; measured 4e-4 to 1.6e-3 rad,
//   5e-3 rad for the moored equation of motion, which settles on its lines
//   as it starts). Measured 0.08 rad hinged, 0.17 rad moored. A hinged body that follows the water's
//   horizontal excursion at its draft, (H/2) coth(kh) = 0.07 m for the
//   0.14 m coarse wave, over its 0.8 m arm would roll by 0.09 rad; it is
//   heavier than the water it displaces would be on that arm and lags, so
//   less. A roll above 0.3 rad (17 degrees) would be more than the water
//   moves: upper bound.
// - It stays attached. Hinged: the centre stays at the arm's length
//   (0.80 m) from the hinge to 1e-9 m, and the hinge reaction before the
//   waves pulls down (R_y < 0: the body is 0.04 m deeper than it floats,
//   excess buoyancy 188 N/m), between 0.3 and 1.5 times that (the MPS
//   buoyancy of a coarse body is not exact; measured, printed). Moored: each
//   line's tension column is k (L - L0) when L > L0 and exactly 0 when slack,
//   with L from the body's state; both lines are taut before the waves
//   arrive (the pretension); no line is stretched by more than 10 % (the
//   body stays within the anchors' reach; the design stretch is 0.95 %, the
//   snap after a slack spell measured up to 4.1 %); the centre stays within
//   0.25 m of its place.
// - Nothing escapes: the run raises no SimulationError (a particle leaving
//   the domain stops it), every fluid particle stays inside the flume's box
//   (+ l0), and at most 5 fluid particles at once are deeper than l0/2
//   inside the body's hull, an eighth of the 40 lattice points there: a
//   hull that let water through would fill. The equation-of-motion body (a
//   wall in eq 9) keeps every particle out; the passive solid, whose
//   particles are fluid of the body's density re-placed rigidly each step,
//   lets water washing over its deck into its top rows when the moored body
//   rolls by 10 degrees (measured: at most 3 at once, from 5.3 s).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "app/scene.hpp"
#include "bodies/rigid_math.hpp"

using namespace mps2d;

namespace {

constexpr double kL0 = 0.04, kDepth = 0.84, kXc = 2.5, kYc = 0.80;  // centre: draft 0.16 m
constexpr double kB = 0.48, kH = 0.24, kK = 15000.0;
constexpr double kEndTime = 5.5, kWindowStart = 4.0, kQuietEnd = 1.0;

// As the scene file's comments: excess buoyancy rho g B (draft - rho_b H / rho),
// shared by two lines at 45 degrees from the bottom corners to the bed.
double excessBuoyancy() { return 1000.0 * 9.81 * kB * (kDepth - (kYc - 0.5 * kH) - 500.0 * kH / 1000.0); }
double lineLengthAtRest() { return (kYc - 0.5 * kH) * std::sqrt(2.0); }
double restLength() { return lineLengthAtRest() - excessBuoyancy() / (2.0 * std::sin(bodies::kPi / 4)) / kK; }
Vec2 anchor(int i) { return Vec2(kXc + (i == 0 ? -1.0 : 1.0) * (0.5 * kB + (kYc - 0.5 * kH)), 0.0); }
Vec2 attachment(int i) { return Vec2((i == 0 ? -0.5 : 0.5) * kB, -0.5 * kH); }

std::vector<std::string> overrides(const std::string& model, const std::string& hold) {
  std::ostringstream m;
  m.precision(17);
  for (int i = 0; i < 2; ++i)
    m << (i ? "; " : "") << anchor(i).x() << " 0 " << attachment(i).x() << " " << attachment(i).y() << " " << kK << " "
      << restLength();
  return {"domain.l0=0.04", "water.flume.height=0.84", "wavemaker.paddle.depth=0.84", "tank.main.width=6.4",
          "water.flume.width=6.0", "absorber.end.x_end=6.0", "time.end_time=5.5", "output.snapshot_interval=0",
          "gauge.g4.x=1.5", "gauge.g5.x=2.5", "gauge.g6.x=3.5", "gauge.r1.x=3.8", "gauge.r2.x=4.3",
          "body.breakwater.model=" + model, "body.breakwater.hold=" + hold, "body.breakwater.x=2.5",
          "body.breakwater.y=0.80", "body.breakwater.hinge_x=2.5", "body.breakwater.moorings=" + m.str()};
}

std::size_t column(const std::vector<std::string>& cols, const std::string& name) {
  for (std::size_t i = 0; i < cols.size(); ++i)
    if (cols[i] == name) return i;
  ADD_FAILURE() << "no column " << name;
  return 0;
}

class Breakwater : public ::testing::TestWithParam<std::tuple<std::string, std::string>> {};

}  // namespace

TEST_P(Breakwater, MovesStaysAttachedAndNothingEscapes) {
  const auto [model, hold] = GetParam();
  const bool hinged = hold == "hinge";
  const std::string tag = model + "/" + hold + ": ";
  auto d = readScene(std::string(MPS2D_SOURCE_DIR) + "/data/flume_breakwater.ini", overrides(model, hold));
  auto b = buildScene(d);
  Simulation& sim = *b.sim;
  ASSERT_EQ(sim.bodies().size(), 1u);
  const FloatingBody& body = *sim.bodies()[0];
  EXPECT_EQ(body.model(), model);
  const auto cols = body.seriesColumns();
  const Vec2 hinge(kXc, 0.0);
  const double L0 = restLength(), T0 = excessBuoyancy() / (2.0 * std::sin(bodies::kPi / 4));

  double th_min = 1e9, th_max = -1e9, quiet_roll = 0, worst_arm = 0, worst_tension = 0, worst_stretch = 0,
         worst_drift = 0, quiet_Ry = 0, quiet_T[2] = {1e9, 1e9};
  int quiet_n = 0, slack_steps[2] = {0, 0}, steps = 0;
  std::size_t escaped = 0, inside = 0, inside_max = 0;
  const double x_lo = -0.4 - kL0, x_hi = 6.0 + kL0, y_lo = -kL0, y_hi = 1.4 + kL0;
  while (sim.time() < d.end_time) {
    ASSERT_NO_THROW(sim.step(d.end_time)) << tag << "at t = " << sim.time();
    ++steps;
    const double t = sim.time();
    const RigidState& s = body.state();
    std::vector<double> row;
    body.appendSeries(row);
    ASSERT_EQ(row.size(), cols.size());
    if (t >= kWindowStart) {
      th_min = std::min(th_min, s.angle);
      th_max = std::max(th_max, s.angle);
    }
    if (t < kQuietEnd) quiet_roll = std::max(quiet_roll, std::abs(s.angle));
    if (hinged) {
      worst_arm = std::max(worst_arm, std::abs((s.centre - hinge).norm() - kYc));
      if (t < kQuietEnd && t > 0.3) {
        quiet_Ry += row[column(cols, "hinge_Fy")];
        ++quiet_n;
      }
    } else {
      for (int i = 0; i < 2; ++i) {
        const double L = (s.centre + bodies::rotate(attachment(i), s.angle) - anchor(i)).norm();
        const double T = row[column(cols, "mooring" + std::to_string(i + 1) + "_T")];
        const double expected = L > L0 ? kK * (L - L0) : 0.0;
        worst_tension = std::max(worst_tension, std::abs(T - expected));
        if (L <= L0) {
          EXPECT_EQ(T, 0.0) << tag << "a slack line carries tension at t = " << t;
          ++slack_steps[i];
        }
        worst_stretch = std::max(worst_stretch, (L - L0) / L0);
        if (t < kQuietEnd && t > 0.3) quiet_T[i] = std::min(quiet_T[i], T);
      }
    }
    worst_drift = std::max(worst_drift, (s.centre - Vec2(kXc, kYc)).norm());
    // Fluid inside the flume's box and outside the hull (by more than l0/2).
    const auto& p = sim.particles();
    const std::size_t inside_before = inside;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.kind[i] != Kind::Fluid) continue;
      const Vec2& x = p.pos[i];
      escaped += x.x() < x_lo || x.x() > x_hi || x.y() < y_lo || x.y() > y_hi;
      const Vec2 q = bodies::rotate(x - s.centre, -s.angle);
      inside += std::abs(q.x()) < 0.5 * kB - 0.5 * kL0 && std::abs(q.y()) < 0.5 * kH - 0.5 * kL0;
    }
    inside_max = std::max(inside_max, inside - inside_before);
  }
  const double roll = 0.5 * (th_max - th_min);
  std::printf("%sroll amplitude over [%.1f, %.1f] s %.4f rad (%.2f deg), before the waves %.2e rad; steps %d; "
              "fluid escaped %zu, inside the hull %zu particle-steps (at most %zu at once); centre drift at most %.4f m\n",
              tag.c_str(), kWindowStart, kEndTime, roll, roll * 180.0 / bodies::kPi, quiet_roll, steps, escaped, inside,
              inside_max, worst_drift);
  EXPECT_GT(roll, 0.01) << tag;
  EXPECT_GT(roll, 5.0 * quiet_roll) << tag;
  EXPECT_LT(roll, 0.3) << tag;
  EXPECT_EQ(escaped, 0u) << tag;
  EXPECT_LE(inside_max, 5u) << tag;
  EXPECT_LT(worst_drift, 0.25) << tag;
  if (hinged) {
    const double Ry = quiet_Ry / quiet_n;
    std::printf("%sarm length error at most %.2e m; mean hinge R_y over [0.3, 1.0] s %.1f N/m (excess buoyancy "
                "%.1f N/m)\n",
                tag.c_str(), worst_arm, Ry, excessBuoyancy());
    EXPECT_LT(worst_arm, 1e-9) << tag;
    EXPECT_LT(Ry, -0.3 * excessBuoyancy()) << tag;
    EXPECT_GT(Ry, -1.5 * excessBuoyancy()) << tag;
  } else {
    std::printf("%slowest tension over [0.3, 1.0] s %.1f, %.1f N/m (design pretension %.1f N/m); slack steps %d, %d "
                "of %d; largest stretch %.2f %%; tension column against k (L - L0): %.2e N/m\n",
                tag.c_str(), quiet_T[0], quiet_T[1], T0, slack_steps[0], slack_steps[1], steps, 100 * worst_stretch,
                worst_tension);
    EXPECT_LT(worst_tension, 1e-9 * kK) << tag;
    for (int i = 0; i < 2; ++i) EXPECT_GT(quiet_T[i], 0.0) << tag << "line " << i + 1 << " slack before the waves";
    EXPECT_LT(worst_stretch, 0.10) << tag;
  }
}

INSTANTIATE_TEST_SUITE_P(ModelsAndHolds, Breakwater,
                         ::testing::Combine(::testing::Values("passive_solid", "equation_of_motion"),
                                            ::testing::Values("hinge", "moorings")),
                         [](const ::testing::TestParamInfo<Breakwater::ParamType>& info) {
                           return std::get<0>(info.param) + "_" + std::get<1>(info.param);
                         });
