// Still water in the section-3.1 tank (0.7 m wide, 0.3 m deep, l0 = 0.01 m):
// the analytical reference is the hydrostatic pressure P = rho g (depth) and a
// fluid at rest.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <map>

#include "validation_support.hpp"

using namespace mps2d;

namespace {

struct StillWaterFigures {
  std::map<int, std::pair<double, double>> bins;  // bin -> (sum P, sum depth), with count below
  std::map<int, int> counts;
  double max_speed = 0.0, rms_speed_late = 0.0;
  double level0 = 0.0, level_late = 0.0;
};

// Free-surface height: mean over 1 cm columns of the highest particle, plus
// half a spacing (the surface lies l0/2 above the top particles).
double surfaceLevel(const Particles& p, double l0, double x0, double x1) {
  std::map<long, double> top;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != Kind::Fluid || p.pos[i].x() < x0 || p.pos[i].x() > x1) continue;
    const long c = std::lround(std::floor(p.pos[i].x() / l0));
    auto it = top.find(c);
    if (it == top.end() || p.pos[i].y() > it->second) top[c] = p.pos[i].y();
  }
  double s = 0.0;
  for (const auto& [c, y] : top) s += y;
  return s / double(top.size()) + 0.5 * l0;
}

StillWaterFigures runStillWater() {
  auto d = readScene(validation::dataPath("still_water.ini"));
  auto b = buildScene(d);
  Simulation& sim = *b.sim;
  const double l0 = sim.settings().l0, rho = 1000.0, g = 9.81, h = 0.3, bin = 0.03;
  StillWaterFigures f;
  // Level away from the walls, where the meniscus-like wall layer sits.
  f.level0 = surfaceLevel(sim.particles(), l0, 0.05, 0.65);
  int late_samples = 0;
  double late_level = 0.0, sum_u2 = 0.0;
  long n_u2 = 0;
  while (sim.time() < d.end_time - 1e-9) {
    const auto r = sim.step(d.end_time);
    f.max_speed = std::max(f.max_speed, r.max_speed);
    if (sim.time() < 1.0 || r.step % 10 != 0) continue;
    const auto& p = sim.particles();
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.kind[i] != Kind::Fluid) continue;
      const double depth = h - p.pos[i].y();
      sum_u2 += p.vel[i].squaredNorm();
      ++n_u2;
      if (depth <= 2.0 * l0) continue;  // below the top two particle layers only
      const int k = static_cast<int>(depth / bin);
      f.bins[k].first += p.pressure[i];
      f.bins[k].second += depth;
      ++f.counts[k];
    }
    if (sim.time() > 1.5) {
      late_level += surfaceLevel(p, l0, 0.05, 0.65);
      ++late_samples;
    }
  }
  f.rms_speed_late = std::sqrt(sum_u2 / double(n_u2));
  f.level_late = late_level / late_samples;
  (void)rho;
  (void)g;
  return f;
}

}  // namespace

TEST(StillWaterValidation, HydrostaticPressureRestAndLevel) {
  const auto f = runStillWater();
  const double rho = 1000.0, g = 9.81, l0 = 0.01;
  // 1. Time-averaged pressure (t in [1, 2] s) in 3 cm depth bins below the
  //    top two layers within 5 % of rho g depth. Exception, measured and
  //    explained in the README: the first bin (depth 2-3 cm, the third
  //    layer) carries the extra pressure that holds the surface layers up
  //    (their gradient stencil is one-sided); it is held to 0.25 rho g l0
  //    absolute instead (measured +6.9 %, i.e. 0.17 rho g l0).
  for (const auto& [k, sums] : f.bins) {
    const double p_mean = sums.first / f.counts.at(k), d_mean = sums.second / f.counts.at(k);
    const double rel = p_mean / (rho * g * d_mean) - 1.0;
    std::printf("  depth %.3f m: <P> = %7.1f Pa, rho g d = %7.1f Pa, deviation %+.2f %% (%+.2f rho g l0)\n", d_mean,
                p_mean, rho * g * d_mean, 100.0 * rel, (p_mean - rho * g * d_mean) / (rho * g * l0));
    if (d_mean < 3.0 * l0)
      EXPECT_LT(std::abs(p_mean - rho * g * d_mean), 0.25 * rho * g * l0) << "at depth " << d_mean;
    else
      EXPECT_LT(std::abs(rel), 0.05) << "at depth " << d_mean;
  }
  // 2. Rest. The fluid must stay at rest up to the free-surface layer's
  //    jitter. Measured (default solver, 2 threads): max speed 0.16 m/s, rms
  //    over t in [1, 2] s 0.03 m/s. Bounds: max < 0.25 m/s (0.15 sqrt(g h),
  //    well below any sloshing mode, which starts at ~0.5 m/s once a layer
  //    instability grows), rms < 0.05 m/s (a kinetic energy 3 % of rho g h^2 W/200).
  std::printf("  max speed %.3f m/s, rms speed (t >= 1 s) %.4f m/s\n", f.max_speed, f.rms_speed_late);
  EXPECT_LT(f.max_speed, 0.25);
  EXPECT_LT(f.rms_speed_late, 0.05);
  // 3. The level drifts by less than half a particle spacing.
  std::printf("  level at t = 0: %.4f m, mean over t in [1.5, 2] s: %.4f m (drift %+.2f l0)\n", f.level0, f.level_late,
              (f.level_late - f.level0) / l0);
  EXPECT_LT(std::abs(f.level_late - f.level0), 0.5 * l0);
}

// The settled water's volume under solver.reference_lattice = hexagonal
// (docs/pressure.md). Reference: an incompressible liquid
// keeps its volume, so once the square start lattice has rearranged, the
// interior's particles must still take l0^2 each.
// The figure is the area per particle in a box of the interior (x 0.1-0.6 m,
// y 0.06-0.19 m: its edges on the start lattice's cell edges, so it holds
// exactly 100 x 26 particles at t = 0), averaged over t in [2, 2.5] s, every
// 50 steps (11 samples), at l0 = 0.005 m where the interior is deep enough
// (26 rows) for its count to resolve 0.2 %.
// Measured: the square reference (the default) gives 1.0131 here (the
// rearranged packing's n at l0^2 per particle is about 9.13, against the
// square lattice's n0 of 9.013, so the density term spreads it out), the
// hexagonal one 0.9995. Tolerance 0.5 %: the count's own scatter is about
// 0.2 %, and the square reference's 1.3 % fails it.
TEST(StillWaterValidation, HexagonalReferenceKeepsTheSettledInteriorsArea) {
  auto d = readScene(validation::dataPath("still_water.ini"),
                     {"domain.l0=0.005", "time.end_time=2.5", "solver.reference_lattice=hexagonal"});
  auto b = buildScene(d);
  Simulation& sim = *b.sim;
  const double l0 = sim.settings().l0, x0 = 0.1, x1 = 0.6, y0 = 0.06, y1 = 0.19;
  const auto boxCount = [&] {
    long n = 0;
    const auto& p = sim.particles();
    for (std::size_t i = 0; i < p.size(); ++i)
      n += p.kind[i] == Kind::Fluid && p.pos[i].x() > x0 && p.pos[i].x() < x1 && p.pos[i].y() > y0 && p.pos[i].y() < y1;
    return n;
  };
  ASSERT_EQ(boxCount(), 100 * 26);
  double sum_area = 0.0;
  int samples = 0;
  while (sim.time() < d.end_time - 1e-9) {
    const auto r = sim.step(d.end_time);
    if (sim.time() < 2.0 - 1e-9 || r.step % 50 != 0) continue;
    sum_area += (x1 - x0) * (y1 - y0) / (double(boxCount()) * l0 * l0);
    ++samples;
  }
  ASSERT_EQ(samples, 11);
  const double area = sum_area / samples;
  std::printf("  %s reference: interior area per particle over t in [2, 2.5] s %.4f l0^2\n",
              referenceLatticeName(sim.settings().reference_lattice), area);
  EXPECT_LT(std::abs(area - 1.0), 0.005);
}

// The solved free surface (solver.free_surface_pressure = solved, with
// solver.surface_gradient = own_density and the hexagonal reference;
// docs/pressure.md). Reference: still water keeps its
// volume, so its level stays at the 0.300 m column it started as, and its
// pressure is hydrostatic below that level, P = rho g (0.300 - y).
// With eq 13's Dirichlet surface the top row is not held by the pressure
// equation: its top l0 crowds to 1.5-1.7 particles per l0^2 and the level
// falls 0.6-0.8 l0 (hexagonal reference; the square one's 1.2 % expansion
// happens to cancel that at this spacing). Figures over t in [2, 3] s,
// every 10 steps, l0 = 0.01 m:
//  - the level (surfaceLevel: the top particles plus l0/2, x 0.05-0.65 m)
//    within 0.25 l0 of 0.300 m; measured +0.00 l0 (the Dirichlet surface:
//    -0.62 l0, which fails);
//  - the mean of P - rho g (0.300 - y) over fluid more than 3 l0 below
//    0.300 m, in 3 cm depth bins, within 0.25 rho g l0 in every bin;
//    measured -0.032 to +0.029 (the Dirichlet surface: -0.63, and the
//    solved surface with eq 4's d/n0: +0.73 to +0.78, both failing; the
//    latter's level, -0.27 l0, would fail too).
TEST(StillWaterValidation, SolvedSurfaceKeepsTheLevelAndTheHydrostaticPressure) {
  auto d = readScene(validation::dataPath("still_water.ini"),
                     {"time.end_time=3", "solver.reference_lattice=hexagonal", "solver.free_surface_pressure=solved",
                      "solver.surface_gradient=own_density"});
  auto b = buildScene(d);
  Simulation& sim = *b.sim;
  const double l0 = sim.settings().l0, rho = 1000.0, g = 9.81, h = 0.3, bin = 0.03;
  std::map<int, std::pair<double, long>> excess;  // bin -> (sum of P - rho g (h - y), count)
  double level = 0.0;
  int samples = 0;
  while (sim.time() < d.end_time - 1e-9) {
    const auto r = sim.step(d.end_time);
    if (sim.time() < 2.0 - 1e-9 || r.step % 10 != 0) continue;
    const auto& p = sim.particles();
    level += surfaceLevel(p, l0, 0.05, 0.65);
    ++samples;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double depth = h - p.pos[i].y();
      if (p.kind[i] != Kind::Fluid || depth <= 3.0 * l0) continue;
      auto& e = excess[static_cast<int>(depth / bin)];
      e.first += p.pressure[i] - rho * g * depth;
      ++e.second;
    }
  }
  ASSERT_EQ(samples, 101);
  level /= samples;
  std::printf("  level over t in [2, 3] s: %.4f m (%+.2f l0 from the column's 0.300 m)\n", level, (level - h) / l0);
  EXPECT_LT(std::abs(level - h), 0.25 * l0);
  for (const auto& [k, e] : excess) {
    const double mean = e.first / double(e.second) / (rho * g * l0);
    std::printf("  depth %.2f-%.2f m: P - rho g (0.300 - y) = %+.3f rho g l0\n", k * bin, (k + 1) * bin, mean);
    EXPECT_LT(std::abs(mean), 0.25) << "depth bin " << k;
  }
}
