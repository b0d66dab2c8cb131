// Impact pressure of a 2-D dam break on the downstream wall against the
// experiment of Lobovsky et al. (2014), H = 0.3 m (data/dambreak_lobovsky.ini,
// l0 = 0.01 m): their measured run of sensor 1 (3 mm above the floor,
// data/reference/lobovsky2014/sensor1_run_fig18.dat, t* = t sqrt(g/H),
// P* = p / (rho g H)).
//
// What is checked, and against what:
// - the level after the first impact, the mean of P* over t* in [3.5, 5]
//   (the water piled against the wall, quasi-static): within 10 % of the
//   experiment's (0.681). Measured 0.686 (l0 = 0.01 m; 0.688 before the fixed-step grid) and 0.696 (0.005 m).
//   A solver whose pressure were off by rho g (depth) or whose wall layer
//   leaked would miss it.
// - no fall to zero while the sensor is under water: from the impact to
//   t* = 6, at most 1 % of the samples below 0.02 (the experiment has none).
// - the front's arrival (P* first above 0.05): within 10 % of the
//   experiment's t* = 2.443. The experiment's gate takes t* ~ 0.4 to clear
//   the column, so a released-at-once column should arrive no later; at
//   l0 = 0.01 m it arrives 8 % later (2.630; 2.512 at 0.005 m), the coarse
//   front's lag.
// - the impulse, the integral of P* dt* over t* = 0.5 (87 ms) from the
//   arrival (analysis::impactFigures): within 25 % of this run's 0.823.
//   Measured 0.734 at the scene's step; 0.717 the median of nine runs with
//   the step spread over +-5 % (docs/pressure.md), 0.67-0.72
//   under every scheme measured.
// Not checked, reported: the first impact's peak. mps2d's is 10.6 at
// l0 = 0.01 m (8.9 at 0.005 m) against 3.04 in this run and a median of 3.12
// (2.5-97.5 %: 2.56-4.46) over the experiment's 100 runs. It is chaotic:
// runs whose step differs by 1-5 % peak between 4.6 and 23 (docs/pressure.md),
// and it is the impulse over one step, falling as the step grows, while the
// arrival, impulse and post-impact pressure converge with l0 (docs/pressure.md).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "app/runner.hpp"
#include "app/scene.hpp"
#include "analysis/pressure_analysis.hpp"
#include "validation_support.hpp"

namespace fs = std::filesystem;

namespace {

constexpr double kRho = 997.0, kG = 9.81, kH = 0.3;

using mps2d::analysis::Series;

// time and probe_s1 of the run's series CSV, scaled.
Series readRun(const fs::path& csv) {
  std::ifstream in(csv);
  Series r;
  std::string line;
  std::getline(in, line);
  std::vector<std::string> cols;
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) cols.push_back(c);
  std::size_t it = cols.size(), ip = cols.size();
  for (std::size_t i = 0; i < cols.size(); ++i) {
    if (cols[i] == "time") it = i;
    if (cols[i] == "probe_s1") ip = i;
  }
  if (it == cols.size() || ip == cols.size()) return r;
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) v.push_back(std::strtod(c.c_str(), nullptr));
    if (v.size() != cols.size()) continue;
    r.t.push_back(v[it] * std::sqrt(kG / kH));
    r.y.push_back(v[ip] / (kRho * kG * kH));
  }
  return r;
}

}  // namespace

TEST(DamBreakPressureValidation, LobovskySensorOneLevelAndArrival) {
  const Series exp = mps2d::analysis::readTwoColumns(mps2d::validation::referencePath("lobovsky2014/sensor1_run_fig18.dat"));
  ASSERT_GT(exp.t.size(), 20000u) << "cannot read data/reference/lobovsky2014/sensor1_run_fig18.dat";
  const auto e = mps2d::analysis::impactFigures(exp);
  // The shipped run itself: the numbers the header and the test quote.
  EXPECT_NEAR(e.level, 0.681, 0.002);
  EXPECT_NEAR(e.arrival, 2.443, 0.002);
  EXPECT_EQ(e.low_fraction, 0.0);
  EXPECT_NEAR(e.impulse, 0.823, 0.002);

  const auto d = mps2d::readScene(mps2d::validation::dataPath("dambreak_lobovsky.ini"),
                                  {"output.snapshot_interval=0"});
  const fs::path out = fs::temp_directory_path() / ("test_dambreak_pressure_" + std::to_string(::getpid()));
  mps2d::RunControl ctl;
  const auto sum = mps2d::runScene(d, out, ctl);
  ASSERT_TRUE(sum.completed) << sum.failure;
  const Series run = readRun(sum.csv);
  fs::remove_all(out);
  ASSERT_GT(run.t.size(), 1000u);
  const auto m = mps2d::analysis::impactFigures(run);
  std::printf("[measured] sensor 1 (3 mm): front t* %.3f (experiment %.3f), peak %.2f rho g H at t* %.3f "
              "(experiment %.2f at %.3f; Table 2 median 3.12, 2.5-97.5 %% 2.56-4.46), level over t* 3.5-5 %.3f "
              "(experiment %.3f), samples below 0.02 after the impact %.2f %%\n",
              m.arrival, e.arrival, m.peak, m.t_peak, e.peak, e.t_peak, m.level, e.level, 100.0 * m.low_fraction);
  std::printf("[measured] impulse over t* %.1f from the arrival %.3f (experiment %.3f), peak of the t* %.2f "
              "window mean %.2f (experiment %.2f)\n",
              mps2d::analysis::kImpulseSpan, m.impulse, e.impulse, mps2d::analysis::kImpactWindow, m.window_peak,
              e.window_peak);
  EXPECT_NEAR(m.level, e.level, 0.10 * e.level);
  EXPECT_LE(m.low_fraction, 0.01);
  EXPECT_NEAR(m.arrival, e.arrival, 0.10 * e.arrival);
  EXPECT_NEAR(m.impulse, e.impulse, 0.25 * e.impulse);
}
