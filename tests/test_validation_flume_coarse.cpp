// A coarse flume (seed section 3.2, l0 = 0.04 m, 6 m, 7 s): the piston makes
// waves of the paddle's period and about the target height, the absorber
// takes them out, and no water gets behind the paddle.
//
// Reference: linear theory (waves/wave_theory.hpp): T = 1.285 s (seed Table
// 1, low tide, 4.0 s prototype) and H = 0.2 m at h = 0.84 m (0.82 m is not a
// whole number of 0.04 m spacings). Tolerances: period within 2 %; height
// at 1 m from the paddle within 30 % of 0.2 m (at 5 particles per wave
// height the MPS waves lose height as they run: measured at l0 = 0.04 m in
// the 12 m flume, 0.142, 0.121, 0.107 m at 4, 5, 6 m); inside the absorber,
// 1.5 m in, less than half the height at 2 m.
#include <gtest/gtest.h>

#include <cmath>

#include "app/scene.hpp"
#include "analysis/roll_analysis.hpp"
#include "analysis/wave_analysis.hpp"
#include "waves/piston_wavemaker.hpp"

using namespace mps2d;

namespace {

const char* kScene =
    "[domain]\nl0 = 0.04\n[fluid]\nviscosity = 0\n"
    "[time]\nend_time = 7.0\nadaptive = true\ncourant = 0.2\ndt = 0.005\n"
    "[tank.main]\nx = -0.4\nwidth = 6.4\nheight = 1.2\n"
    "[wavemaker.paddle]\nx = -0.16\nwidth = 0.16\nheight = 1.12\nperiod = 1.285\nwave_height = 0.2\ndepth = 0.84\n"
    "[water.flume]\nx = 0\ny = 0\nwidth = 6.0\nheight = 0.84\n"
    "[absorber.end]\nx_end = 6.0\n"
    "[gauge.g1]\nx = 1.0\n[gauge.g2]\nx = 2.0\n[gauge.zone]\nx = 5.0\n";

}  // namespace

TEST(ValidationFlumeCoarse, WavemakerMakesTheWaveAndTheAbsorberTakesItOut) {
  auto d = parseScene(kScene, "coarse_flume.ini");
  auto b = buildScene(d);
  Simulation& sim = *b.sim;
  const auto* paddle = dynamic_cast<const PistonWavemaker*>(sim.drivers().at(0).get());
  ASSERT_NE(paddle, nullptr);
  ASSERT_EQ(b.gauges.size(), 3u);
  std::vector<analysis::Series> eta(3);
  std::size_t behind = 0;
  while (sim.time() < d.end_time) {
    sim.step(d.end_time);
    for (std::size_t g = 0; g < 3; ++g) {
      eta[g].t.push_back(sim.time());
      eta[g].y.push_back(b.gauges[g].elevation(sim.particles()));
    }
    const double face = paddle->displacement(sim.time());  // the face is at x = X(t)
    const auto& p = sim.particles();
    std::size_t n = 0;
    for (std::size_t i = 0; i < p.size(); ++i) n += p.kind[i] == Kind::Fluid && p.pos[i].x() < face - 0.5 * d.sim.l0;
    behind = std::max(behind, n);
  }
  EXPECT_EQ(behind, 0u) << "fluid particles got behind the paddle's face";
  const double T = 1.285, dt = 0.01, ta = 4.5, tb = 7.0;
  auto uniform = [&](std::size_t g) {
    analysis::UniformSeries u;
    u.t0 = 0.0;
    u.dt = dt;
    u.y = analysis::resample(eta[g], 0.0, d.end_time, dt);
    return u;
  };
  const auto u1 = uniform(0), u2 = uniform(1), uz = uniform(2);
  const double period = analysis::dominantWavePeriod(u2, ta, tb, 0.7 * T, 1.5 * T);
  const double H1 = 2.0 * analysis::fitHarmonics(u1, T, ta, tb, 2).amplitude(1);
  const double H2 = 2.0 * analysis::fitHarmonics(u2, T, ta, tb, 2).amplitude(1);
  const double Hz = 2.0 * analysis::fitHarmonics(uz, T, ta, tb, 2).amplitude(1);
  std::printf("coarse flume: period at 2 m %.4f s (paddle %.3f s); first-harmonic height %.4f m at 1 m, %.4f m at 2 m, "
              "%.4f m at 5 m (in the absorber); target 0.2 m\n",
              period, T, H1, H2, Hz);
  EXPECT_NEAR(period, T, 0.02 * T);
  EXPECT_NEAR(H1, 0.2, 0.3 * 0.2);
  EXPECT_LT(Hz, 0.5 * H2);
}
