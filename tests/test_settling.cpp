// The settling options of a new scene: body.NAME.release_time (the body is
// held at its initial state, at rest, over every step starting before it;
// bodies/constraints.hpp) and gauge.NAME.zero_at (the gauge's datum is
// re-read at the first series row with t >= zero_at; core/sampling.hpp).
//
// Scene: a tank 0.8 m wide with still water 0.2 m deep at l0 = 0.02 m
// (about 500 particles), a box 0.2 m x 0.1 m of density 500 kg/m^3 centred
// on the surface (its weight W = 98.1 N/m), a gauge at x = 0.15 m; fixed
// dt = 2 ms. Each run takes well under a second.
//
// References and tolerances (measured with this scene, both models):
//  - held: the box's x, y, theta, vx, vy, omega equal their initial values
//    exactly (tolerance 0) in every row before release_time, and the box has
//    moved by more than 0.1 mm 0.1 s after it (it sinks by about 1 mm in the
//    first 0.05 s; the lattice has sunk under it while it was held);
//  - the release spike: the largest |F_y| over the first 0.05 s of a box
//    free from t = 0 is 13.5 W (equation_of_motion) and 4.15 W
//    (passive_solid); over the first 0.05 s after a release at 0.3 s it is
//    1.07 W and 0.97 W. Required: below 1.5 W after release, and at least
//    2.5 times smaller than at t = 0;
//  - zero_at = 0.3 s in still water: the gauge reads |eta| <= 1.1 mm from
//    0.3 s to 1 s (bound 2 mm, 0.1 l0), while a gauge with the t = 0 datum
//    reads a mean of -6.4 mm there (required below -4 mm: the settling
//    offset zero_at is for).
// Resume across release_time and zero_at: tests/test_checkpoint.cpp.
#include <gtest/gtest.h>
#include <omp.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "app/runner.hpp"
#include "app/scene.hpp"
#include "config/options.hpp"

namespace fs = std::filesystem;
using namespace mps2d;

namespace {

const char* kBox = R"([domain]
l0 = 0.02
[fluid]
density = 1000
viscosity = 1e-6
[time]
end_time = 0.6
dt = 0.002
[output]
snapshot_interval = 0.6
stem = box
[tank.main]
width = 0.8
height = 0.5
[water.main]
x = 0
y = 0
width = 0.8
height = 0.2
[gauge.g]
x = 0.15
)";

const char* kBody = R"([body.box]
model = equation_of_motion
x = 0.4
y = 0.2
width = 0.2
height = 0.1
density = 500
)";

constexpr double kWeight = 500 * 0.2 * 0.1 * 9.81;  // [N/m]

fs::path freshDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("mps2d_test_settling_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

/// The series as columns by name.
using Series = std::map<std::string, std::vector<double>>;

Series readSeries(const fs::path& csv) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  for (std::stringstream h(line); std::getline(h, line, ',');) names.push_back(line);
  Series s;
  while (std::getline(in, line)) {
    std::stringstream r(line);
    for (std::size_t k = 0; k < names.size() && std::getline(r, line, ','); ++k) s[names[k]].push_back(std::stod(line));
  }
  return s;
}

/// Runs the scene (with the box when `body`) with these --set overrides.
Series run(const std::string& name, bool body, const std::vector<std::string>& sets) {
  omp_set_num_threads(1);
  const fs::path dir = freshDir(name);
  const fs::path scene = dir / "box.ini";
  std::ofstream(scene) << kBox << (body ? kBody : "");
  RunControl ctl;
  ctl.overrides = sets;
  const RunSummary r = runScene(readScene(scene.string(), sets), dir / "out", ctl);
  EXPECT_TRUE(r.completed) << r.failure;
  Series s = readSeries(dir / "out" / "box_series.csv");
  fs::remove_all(dir);
  return s;
}

/// Largest |F_y| / W over rows with t0 < t <= t1.
double peakForce(const Series& s, double t0, double t1) {
  double peak = 0.0;
  for (std::size_t i = 0; i < s.at("time").size(); ++i)
    if (s.at("time")[i] > t0 && s.at("time")[i] <= t1) peak = std::max(peak, std::abs(s.at("box_Fy")[i]));
  return peak / kWeight;
}

class Release : public ::testing::TestWithParam<const char*> {};

TEST_P(Release, HeldBeforeReleaseTimeAndMovesAfter) {
  const double t_r = 0.1;
  const Series s = run(std::string("held_") + GetParam(), true,
                       {std::string("body.box.model=") + GetParam(), "body.box.release_time=0.1", "time.end_time=0.2"});
  const auto& t = s.at("time");
  std::size_t before = 0;
  double moved = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double dy = s.at("box_y")[i] - 0.2;
    if (t[i] < t_r) {
      ++before;
      EXPECT_EQ(s.at("box_x")[i], 0.4) << "t = " << t[i];
      EXPECT_EQ(dy, 0.0) << "t = " << t[i];
      EXPECT_EQ(s.at("box_theta")[i], 0.0) << "t = " << t[i];
      EXPECT_EQ(s.at("box_vx")[i], 0.0) << "t = " << t[i];
      EXPECT_EQ(s.at("box_vy")[i], 0.0) << "t = " << t[i];
      EXPECT_EQ(s.at("box_omega")[i], 0.0) << "t = " << t[i];
    } else {
      moved = std::max(moved, std::abs(dy));
    }
  }
  EXPECT_GT(before, 40u);
  // The hull force is computed through the hold (the lattice's transient).
  EXPECT_GT(peakForce(s, 0.0, t_r), 0.2);
  EXPECT_GT(moved, 1e-4) << "the box did not move after its release";
}

TEST_P(Release, SpikeAfterSettlingIsMuchSmallerThanAtTheStart) {
  const std::string model = std::string("body.box.model=") + GetParam();
  const Series free_run = run(std::string("free_") + GetParam(), true, {model, "time.end_time=0.06"});
  const Series held = run(std::string("release_") + GetParam(), true, {model, "body.box.release_time=0.3", "time.end_time=0.36"});
  const double at_start = peakForce(free_run, 0.0, 0.05), at_release = peakForce(held, 0.3, 0.35);
  std::printf("  %s: peak |F_y| / W over 0.05 s: free from t = 0 %.3f, released at 0.3 s %.3f\n", GetParam(), at_start,
              at_release);
  EXPECT_LT(at_release, 1.5);
  EXPECT_GT(at_start, 2.5 * at_release);
}

INSTANTIATE_TEST_SUITE_P(BothModels, Release, ::testing::Values("equation_of_motion", "passive_solid"));

TEST(GaugeZeroAt, StillWaterReadsNearZeroAfterZeroAt) {
  const Series s = run("gauge", false, {"gauge.g.zero_at=0.3", "gauge.h.x=0.6", "gauge.k.x=0.15", "time.end_time=1.0"});
  const auto& t = s.at("time");
  double worst = 0.0, sum_h = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= 0.3) {
      worst = std::max(worst, std::abs(s.at("gauge_g")[i]));
      sum_h += s.at("gauge_h")[i];
      ++n;
    } else {
      // Before zero_at: the t = 0 datum, as gauge k at the same x without zero_at.
      EXPECT_EQ(s.at("gauge_g")[i], s.at("gauge_k")[i]) << "t = " << t[i];
    }
  ASSERT_GT(n, 300);
  std::printf("  zero_at gauge: max |eta| after 0.3 s %.5f m; t = 0 datum gauge: mean %.5f m\n", worst, sum_h / n);
  EXPECT_LT(worst, 0.002);
  EXPECT_LT(sum_h / n, -0.004);
}

std::string inputError(const std::string& extra, const std::vector<std::string>& sets) {
  const fs::path dir = freshDir("bad");
  const fs::path scene = dir / "bad.ini";
  std::ofstream(scene) << kBox << extra << kBody;  // `extra` in [gauge.g]
  std::string msg;
  try {
    readScene(scene.string(), sets);
  } catch (const InputError& e) {
    msg = e.what();
  }
  fs::remove_all(dir);
  return msg;
}

TEST(SettlingBadInput, ZeroAtWithDatumNamesFileKeyAndValue) {
  const std::string e = inputError("datum = 0.2\nzero_at = 0.25\n", {});
  EXPECT_NE(e.find("bad.ini"), std::string::npos) << e;
  EXPECT_NE(e.find("gauge.g.zero_at"), std::string::npos) << e;
  EXPECT_NE(e.find("0.25"), std::string::npos) << e;
  EXPECT_NE(e.find("gauge.g.datum = 0.2 "), std::string::npos) << e;
  // Given on the command line, the message names it.
  EXPECT_NE(inputError("", {"gauge.g.datum=0.2", "gauge.g.zero_at=0.25"}).find("<command line>"), std::string::npos);
  EXPECT_NE(inputError("", {"gauge.g.zero_at=-1"}).find("gauge.g.zero_at"), std::string::npos);
  EXPECT_EQ(inputError("", {"gauge.g.zero_at=0.25"}), "");
}

TEST(SettlingBadInput, ReleaseTimeRefusesAnInitialVelocityAndNegativeTimes) {
  const std::string e = inputError("", {"body.box.release_time=0.2", "body.box.vy=0.1"});
  EXPECT_NE(e.find("body.box.vy"), std::string::npos) << e;
  EXPECT_NE(e.find("release_time"), std::string::npos) << e;
  EXPECT_NE(inputError("", {"body.box.release_time=-0.1"}).find("body.box.release_time"), std::string::npos);
  EXPECT_EQ(inputError("", {"body.box.release_time=0.2"}), "");
}

}  // namespace
