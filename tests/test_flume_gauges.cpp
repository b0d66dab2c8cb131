// Wave gauges and pressure probes (core/sampling.hpp): the kernel's
// lattice normalisation; the free-surface level of a still lattice block, of
// a tilted (sheared) block, with spray above it and over a dry column; the
// pressure of a hydrostatic field inside, at the bed and above the water;
// and both in still water computed by the solver.
#include <gtest/gtest.h>

#include <cmath>

#include "app/scene.hpp"
#include "core/sampling.hpp"

using namespace mps2d;

namespace {

constexpr double kL0 = 0.02, kRho = 1000.0, kG = 9.81;

// Fluid lattice [0, width] x [0, depth + slope x], particle (i, j) at
// ((i + 1/2) l0, (j + 1/2) l0 + slope x_i): a block whose top face is the
// line y = depth + slope x. P = rho g (surface - y).
Particles block(double width, double depth, double slope = 0.0, Particles p = {}) {
  const long nx = std::lround(width / kL0), ny = std::lround(depth / kL0);
  for (long i = 0; i < nx; ++i)
    for (long j = 0; j < ny; ++j) {
      const double x = (i + 0.5) * kL0, y = (j + 0.5) * kL0 + slope * x;
      const std::size_t k = p.add(Kind::Fluid, Role::Fluid, Vec2(x, y), Vec2::Zero(), kRho, -1);
      p.pressure[k] = kRho * kG * (depth + slope * x - y);
    }
  return p;
}

}  // namespace

TEST(FlumeGauges, KernelNormalisationIsNearlyIndependentOfTheOffset) {
  const auto k = surfaceKernel(kL0);
  EXPECT_DOUBLE_EQ(k.h, 1.5 * kL0);
  // c of a full lattice at any point is 1 to within 1 % (the offset
  // dependence the average removes).
  Particles full = block(0.4, 0.4);
  const auto cand = fluidColumn(full, k, 0.2);
  for (double ox : {0.0, 0.13, 0.5, 0.77})
    for (double oy : {0.0, 0.31, 0.5}) {
      const double c = fluidFraction(full, cand, k, Vec2(0.2 + ox * kL0, 0.2 + oy * kL0));
      EXPECT_NEAR(c, 1.0, 0.01) << "offset " << ox << ", " << oy;
    }
  // A lone particle is far below the surface threshold 1/2.
  std::printf("one particle alone: c = %.3f\n", k.weight(0.0) / k.lattice_sum);
  EXPECT_LT(k.weight(0.0) / k.lattice_sum, 0.3);
}

TEST(FlumeGauges, StillLatticeGivesItsTopFace) {
  const Particles p = block(1.0, 0.3);
  const auto k = surfaceKernel(kL0);
  double worst = 0.0;
  for (double x = 0.2; x < 0.8; x += 0.0137) worst = std::max(worst, std::abs(freeSurfaceLevel(p, k, x) - 0.3));
  std::printf("still lattice: worst level error %.3g l0\n", worst / kL0);
  EXPECT_LT(worst, 0.5 * kL0);   // the requirement
  EXPECT_LT(worst, 0.02 * kL0);  // what the reflection symmetry gives
  WaveGauge g("g", 0.5, k);
  g.setDatum(0.3);
  EXPECT_NEAR(g.elevation(p), 0.0, 0.02 * kL0);
}

TEST(FlumeGauges, TiltedSurfaceGivesTheLocalLevel) {
  const double slope = 0.1;
  const Particles p = block(1.0, 0.3, slope);
  const auto k = surfaceKernel(kL0);
  double worst = 0.0;
  for (double x = 0.2; x < 0.8; x += 0.0137)
    worst = std::max(worst, std::abs(freeSurfaceLevel(p, k, x) - (0.3 + slope * x)));
  std::printf("tilted lattice (slope 0.1): worst level error %.3g l0\n", worst / kL0);
  EXPECT_LT(worst, 0.5 * kL0);
  // Not the highest particle of the column: that would be up to
  // slope * support = 0.3 l0 high on the uphill side plus l0/2 low.
  EXPECT_LT(worst, 0.1 * kL0);
}

TEST(FlumeGauges, SprayAboveTheSurfaceAndADryColumn) {
  Particles p = block(1.0, 0.3);
  const auto k = surfaceKernel(kL0);
  // A lone droplet 2 l0 above the surface and a pair 6 l0 above, at the gauge.
  p.add(Kind::Fluid, Role::Fluid, Vec2(0.5, 0.3 + 2 * kL0), Vec2::Zero(), kRho, -1);
  p.add(Kind::Fluid, Role::Fluid, Vec2(0.5, 0.3 + 6 * kL0), Vec2::Zero(), kRho, -1);
  p.add(Kind::Fluid, Role::Fluid, Vec2(0.5 + kL0, 0.3 + 6 * kL0), Vec2::Zero(), kRho, -1);
  const double level = freeSurfaceLevel(p, k, 0.5);
  std::printf("with spray: level error %.3g l0\n", (level - 0.3) / kL0);
  EXPECT_LT(std::abs(level - 0.3), 0.25 * kL0);
  // The highest particle would read 6.5 l0 high.
  EXPECT_TRUE(std::isnan(freeSurfaceLevel(p, k, 2.0)));
  // Walls do not count as water.
  Particles walls;
  for (double y = 0.01; y < 0.6; y += kL0) walls.add(Kind::Wall, Role::Boundary, Vec2(1.5, y), Vec2::Zero(), kRho, 0);
  const Particles w = block(1.0, 0.3, 0.0, walls);
  EXPECT_TRUE(std::isnan(freeSurfaceLevel(w, k, 1.5)));
  EXPECT_NEAR(freeSurfaceLevel(w, k, 0.5), 0.3, 0.02 * kL0);
}

TEST(FlumeGauges, ProbesReadTheHydrostaticPressure) {
  const Particles p = block(1.0, 0.3);
  const auto k = surfaceKernel(kL0);
  for (double y : {0.0, 0.005, 0.05, 0.1503, 0.25, 0.29}) {
    const double exact = kRho * kG * (0.3 - y);
    const double mls = probePressure(p, k, Vec2(0.5037, y), {1, 0.1});
    EXPECT_NEAR(mls, exact, 1e-9 * kRho * kG) << "y = " << y;  // linear fit: exact for a linear field
  }
  // Shepard inside is the symmetric average (exact at a lattice-symmetric
  // point, within 1 % elsewhere); at the bed it is biased by the one-sided
  // stencil, by rho g times the neighbours' mean height (< l0 here).
  const double inside = probePressure(p, k, Vec2(0.5037, 0.1503), {0, 0.1});
  EXPECT_NEAR(inside, kRho * kG * (0.3 - 0.1503), 0.01 * kRho * kG * 0.15);
  const double bed = probePressure(p, k, Vec2(0.5, 0.0), {0, 0.1});
  std::printf("Shepard at the bed: %.1f Pa against %.1f Pa\n", bed, kRho * kG * 0.3);
  EXPECT_LT(bed, kRho * kG * 0.3);
  EXPECT_GT(bed, kRho * kG * (0.3 - kL0));
  // Above the water (c < 0.1): the air's gauge pressure, 0.
  EXPECT_EQ(probePressure(p, k, Vec2(0.5, 0.3 + 2.5 * kL0), {1, 0.1}), 0.0);
  EXPECT_EQ(probePressure(p, k, Vec2(2.0, 0.1), {1, 0.1}), 0.0);
  PressureProbe probe("p", Vec2(0.5, 0.1), k);
  EXPECT_NEAR(probe.pressure(p), kRho * kG * 0.2, 1e-9 * kRho * kG);
  EXPECT_THROW(PressureProbe("bad", Vec2(0, 0), k, {2, 0.1}), std::invalid_argument);
}

TEST(FlumeGauges, StillWaterBySolver) {
  // A small tank, 0.4 m wide, water 0.2 m deep, 0.3 s of the solver: the gauge
  // reads the still level within l0/2 and the probes the hydrostatic
  // pressure within 3 % (below the third layer: README, the known weakness).
  auto d = parseScene(
      "[domain]\nl0 = 0.02\n[time]\nend_time = 0.3\ndt = 2e-3\n[tank.main]\nwidth = 0.4\nheight = 0.3\n"
      "[water.w]\nx = 0\ny = 0\nwidth = 0.4\nheight = 0.2\n",
      "still.ini");
  auto b = buildScene(d);
  Simulation& sim = *b.sim;
  while (sim.time() < d.end_time - 1e-9) sim.step(d.end_time);
  const auto k = surfaceKernel(kL0);
  for (double x : {0.1, 0.2, 0.3}) {
    const double level = freeSurfaceLevel(sim.particles(), k, x);
    std::printf("still water after 0.3 s: level at x = %.2f: %.4f m (%.2f l0 off)\n", x, level, (level - 0.2) / kL0);
    EXPECT_NEAR(level, 0.2, 0.5 * kL0);
  }
  for (double y : {0.0, 0.05, 0.1}) {
    const double P = probePressure(sim.particles(), k, Vec2(0.2, y), {});
    const double exact = kRho * kG * (0.2 - y);
    std::printf("still water after 0.3 s: P(0.2, %.2f) = %.1f Pa, hydrostatic %.1f Pa (%.2f %%)\n", y, P, exact,
                100.0 * (P / exact - 1.0));
    EXPECT_NEAR(P, exact, 0.03 * exact);
  }
}
