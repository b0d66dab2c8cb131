// Analytic tests of the MPS operators (seed eqs 3-7) on a regular lattice.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "core/kernel.hpp"
#include "core/neighbors.hpp"
#include "core/operators.hpp"
#include "core/shifting.hpp"

using namespace mps2d;

namespace {

Particles lattice(int n, double l0, Role role = Role::Fluid) {
  Particles p;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      p.add(role == Role::Fluid ? Kind::Fluid : Kind::Wall, role, Vec2(i * l0, j * l0), Vec2::Zero(), 1000.0, -1);
  return p;
}

std::size_t centre(int n) { return static_cast<std::size_t>((n / 2) * n + n / 2); }

}  // namespace

TEST(Kernel, SeedLinearKernelEq3) {
  // eq 3: w = (re - r)/re on [0, re), 0 beyond.
  EXPECT_DOUBLE_EQ(weight(KernelType::Linear, 0.0, 2.0), 1.0);
  EXPECT_DOUBLE_EQ(weight(KernelType::Linear, 1.0, 2.0), 0.5);
  EXPECT_DOUBLE_EQ(weight(KernelType::Linear, 2.0, 2.0), 0.0);
  EXPECT_DOUBLE_EQ(weight(KernelType::Linear, 3.0, 2.0), 0.0);
}

TEST(Kernel, KoshizukaKernel) {
  EXPECT_DOUBLE_EQ(weight(KernelType::Koshizuka, 1.0, 2.0), 1.0);
  EXPECT_DOUBLE_EQ(weight(KernelType::Koshizuka, 0.5, 2.0), 3.0);
  EXPECT_DOUBLE_EQ(weight(KernelType::Koshizuka, 2.0, 2.0), 0.0);
  EXPECT_TRUE(std::isfinite(weight(KernelType::Koshizuka, 0.0, 2.0)));
  EXPECT_THROW(kernelFromName("gauss"), std::invalid_argument);
}

TEST(Kernel, SlopeIsTheDerivativeOfTheWeight) {
  // weightSlope against a central difference of weight (h = 1e-6 re).
  for (auto k : {KernelType::Linear, KernelType::Koshizuka})
    for (double r : {0.3, 0.9, 1.5, 1.99}) {
      const double h = 2e-6, fd = (weight(k, r + h, 2.0) - weight(k, r - h, 2.0)) / (2 * h);
      EXPECT_NEAR(weightSlope(k, r, 2.0), fd, 1e-6 * std::max(1.0, std::abs(fd))) << kernelName(k) << " r " << r;
    }
  EXPECT_EQ(weightSlope(KernelType::Linear, 2.0, 2.0), 0.0);
  EXPECT_EQ(weightSlope(KernelType::Koshizuka, 2.5, 2.0), 0.0);
}

TEST(Kernel, LatticeConstantsMatchHandSums) {
  // Linear kernel, re = 2.1 l0 with l0 = 1: neighbours at r = 1 (4), sqrt2 (4), 2 (4).
  const auto c = latticeConstants(KernelType::Linear, 1.0, 2.1, 2.1);
  const double n0 = 4 * (2.1 - 1) / 2.1 + 4 * (2.1 - std::sqrt(2.0)) / 2.1 + 4 * (2.1 - 2) / 2.1;
  EXPECT_NEAR(c.n0, n0, 1e-12);
  const double lam = (4 * (2.1 - 1) / 2.1 * 1 + 4 * (2.1 - std::sqrt(2.0)) / 2.1 * 2 + 4 * (2.1 - 2) / 2.1 * 4) / n0;
  EXPECT_NEAR(c.lambda, lam, 1e-12);
  // The constants scale with l0 as n0 ~ 1 and lambda ~ l0^2.
  const auto c2 = latticeConstants(KernelType::Linear, 0.01, 0.021, 0.021);
  EXPECT_NEAR(c2.n0, c.n0, 1e-12);
  EXPECT_NEAR(c2.lambda, c.lambda * 1e-4, 1e-16);
}

class OperatorsOnLattice : public ::testing::TestWithParam<KernelType> {};

TEST_P(OperatorsOnLattice, GradientOfLinearFieldIsExact) {
  // On a full symmetric lattice eq 4 reproduces a linear field's gradient
  // exactly: sum w (r.a) r / r^2 = (n0/d) a by symmetry. Tolerance: round-off.
  const int n = 15;
  const double l0 = 0.01;
  auto p = lattice(n, l0);
  const auto kc = latticeConstants(GetParam(), l0, 2.1 * l0, 3.1 * l0);
  CellGrid g;
  NeighborList nb;
  findNeighbors(p.pos, 3.3 * l0, g, nb);
  std::vector<double> phi(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) phi[i] = 3.0 * p.pos[i].x() - 2.0 * p.pos[i].y() + 7.0;
  std::vector<Vec2> grad;
  gradient(p, nb, kc, phi, grad);
  const auto c = centre(n);
  EXPECT_NEAR(grad[c].x(), 3.0, 1e-9);
  EXPECT_NEAR(grad[c].y(), -2.0, 1e-9);
}

TEST_P(OperatorsOnLattice, LaplacianOfQuadraticFieldIsExact) {
  // eq 6 with lambda of eq 7 from the same lattice: for phi = x^2 + 3 y^2,
  // sum w (phi_j - phi_i) = sum w (x^2 + 3y^2) (odd terms cancel)
  // = 2 sum w r^2 by symmetry, so 2d/(lambda n0) * that = 2d * 2 = 8 = lap phi.
  const int n = 17;
  const double l0 = 0.01;
  auto p = lattice(n, l0);
  const auto kc = latticeConstants(GetParam(), l0, 2.1 * l0, 3.1 * l0);
  CellGrid g;
  NeighborList nb;
  findNeighbors(p.pos, 3.3 * l0, g, nb);
  const auto c = centre(n);
  std::vector<double> phi(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2 x = p.pos[i] - p.pos[c];
    phi[i] = x.x() * x.x() + 3.0 * x.y() * x.y() + 5.0 * x.x();
  }
  std::vector<double> lap;
  laplacian(p, nb, kc, phi, lap);
  EXPECT_NEAR(lap[c], 8.0, 1e-8);
  // The number density at the centre equals the lattice n0.
  std::vector<double> nd;
  numberDensity(p, nb, kc, nd);
  EXPECT_NEAR(nd[c], kc.n0, 1e-12);
}

TEST_P(OperatorsOnLattice, NumberDensityRateIsTheTimeDerivativeOfEq5) {
  // numberDensityRate is dn/dt of eq 5 for the given velocities, taken
  // exactly (Khayyer & Gotoh's higher-order source). Reference: the central
  // difference (n(x + h u) - n(x - h u)) / 2h of numberDensity itself on a
  // jittered lattice moving with a smooth field (no pair within h|u| of re,
  // where w' jumps). Tolerance 1e-6 relative: the difference's O(h^2) error
  // and round-off. A wrong sign or a missing 1/r would be off by O(1).
  const int n = 13;
  const double l0 = 0.01, h = 1e-7;
  auto p = lattice(n, l0);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.1 * l0, 0.1 * l0);
  for (auto& x : p.pos) x += Vec2(jitter(rng), jitter(rng));
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2 x = p.pos[i] / l0;
    p.vel[i] = Vec2(std::sin(x.y()) + 0.3 * x.x(), std::cos(0.7 * x.x()) - 0.2 * x.y());
  }
  const auto kc = latticeConstants(GetParam(), l0, 2.1 * l0, 3.1 * l0);
  CellGrid g;
  NeighborList nb;
  findNeighbors(p.pos, 2.1 * l0, g, nb);
  std::vector<double> rate;
  numberDensityRate(p, nb, kc, Vec2::Zero(), 0.0, rate);
  auto densityAt = [&](double s) {
    Particles q = p;
    for (std::size_t i = 0; i < q.size(); ++i) q.pos[i] += s * p.vel[i];
    NeighborList nq;
    findNeighbors(q.pos, 2.1 * l0, g, nq);
    std::vector<double> nd;
    numberDensity(q, nq, kc, nd);
    return nd;
  };
  const auto plus = densityAt(h), minus = densityAt(-h);
  double worst = 0.0, scale = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double fd = (plus[i] - minus[i]) / (2.0 * h);
    worst = std::max(worst, std::abs(rate[i] - fd));
    scale = std::max(scale, std::abs(fd));
  }
  EXPECT_GT(scale, 1.0);  // the field does change the density
  EXPECT_LT(worst, 1e-6 * scale);
}

TEST_P(OperatorsOnLattice, UniformExpansionDivergenceAndDensityRate) {
  // u = a (x - x_c): div u = 2a. The divergence of velocityDivergence gives
  // it exactly at a full lattice's centre ((d/n0) sum w a r^2/r^2 = d a);
  // numberDensityRate gives the lattice sum a sum w'(r) r, hand-summed here
  // over the 12 neighbours within 2.1 l0 (r = 1, sqrt 2, 2 l0). Negative:
  // an expanding cloud thins. Tolerance: round-off.
  const int n = 11;
  const double l0 = 0.01, a = 3.0;
  auto p = lattice(n, l0);
  const auto c = centre(n);
  for (std::size_t i = 0; i < p.size(); ++i) p.vel[i] = a * (p.pos[i] - p.pos[c]);
  const auto kc = latticeConstants(GetParam(), l0, 2.1 * l0, 3.1 * l0);
  CellGrid g;
  NeighborList nb;
  findNeighbors(p.pos, 2.1 * l0, g, nb);
  std::vector<double> div, rate;
  velocityDivergence(p, nb, kc, Vec2::Zero(), 0.0, div);
  numberDensityRate(p, nb, kc, Vec2::Zero(), 0.0, rate);
  EXPECT_NEAR(div[c], 2.0 * a, 1e-9);
  double hand = 0.0;
  for (double r : {l0, std::sqrt(2.0) * l0, 2.0 * l0}) hand += 4.0 * a * weightSlope(GetParam(), r, 2.1 * l0) * r;
  EXPECT_LT(hand, 0.0);
  EXPECT_NEAR(rate[c], hand, 1e-9 * std::abs(hand));
}

INSTANTIATE_TEST_SUITE_P(Kernels, OperatorsOnLattice, ::testing::Values(KernelType::Linear, KernelType::Koshizuka));

TEST(Neighbors, CellListMatchesBruteForceOnRandomClouds) {
  std::mt19937 rng(42);
  for (int trial = 0; trial < 5; ++trial) {
    std::uniform_real_distribution<double> u(0.0, 1.0 + trial);
    std::vector<Vec2> pos(800);
    for (auto& x : pos) x = Vec2(u(rng), 0.5 * u(rng));
    const double radius = 0.031 * (1 + trial);
    CellGrid g;
    NeighborList a, b;
    findNeighbors(pos, radius, g, a);
    findNeighborsBruteForce(pos, radius, b);
    ASSERT_EQ(a.offset, b.offset);
    for (std::size_t i = 0; i < pos.size(); ++i) {
      std::vector<std::uint32_t> x(a.index.begin() + long(a.begin(i)), a.index.begin() + long(a.end(i)));
      std::vector<std::uint32_t> y(b.index.begin() + long(b.begin(i)), b.index.begin() + long(b.end(i)));
      std::sort(x.begin(), x.end());
      ASSERT_EQ(x, y) << "particle " << i;
      // The stored distance of every pair is the pair's distance (the
      // operators read it instead of the positions).
      for (std::size_t k = a.begin(i); k < a.end(i); ++k)
        ASSERT_NEAR(a.dist[k], (pos[a.index[k]] - pos[i]).norm(), 1e-15) << "particle " << i << " entry " << k;
      for (std::size_t k = b.begin(i); k < b.end(i); ++k)
        ASSERT_NEAR(b.dist[k], (pos[b.index[k]] - pos[i]).norm(), 1e-15) << "particle " << i << " entry " << k;
    }
  }
}

// The search appends rows in per-thread buffers and copies the blocks into
// place (core/neighbors.cpp): the list must be the same, entry for entry, at
// any thread count, including more threads than the loop has work for, and
// with the same CellGrid reused across thread counts (its buffers persist).
TEST(Neighbors, SameListAtEveryThreadCount) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec2> pos(3000);
  for (auto& x : pos) x = Vec2(2.0 * u(rng), u(rng));
  const int threads_before = omp_get_max_threads();
  CellGrid g;
  NeighborList one;
  omp_set_num_threads(1);
  findNeighbors(pos, 0.04, g, one);
  ASSERT_GT(one.pairs(), 5 * pos.size());  // about 7.5 neighbours each
  for (const int t : {2, 3, 8, 1, 2}) {
    omp_set_num_threads(t);
    NeighborList many;
    findNeighbors(pos, 0.04, g, many);
    EXPECT_EQ(many.offset, one.offset) << t << " threads";
    EXPECT_EQ(many.index, one.index) << t << " threads";
    EXPECT_EQ(many.dist, one.dist) << t << " threads";
  }
  // Fewer particles than threads: some threads get no rows.
  const std::vector<Vec2> few(pos.begin(), pos.begin() + 5);
  NeighborList a, b;
  omp_set_num_threads(1);
  findNeighbors(few, 2.5, g, a);
  omp_set_num_threads(8);
  findNeighbors(few, 2.5, g, b);
  EXPECT_EQ(a.offset, b.offset);
  EXPECT_EQ(a.index, b.index);
  EXPECT_EQ(a.pairs(), 20u);
  omp_set_num_threads(threads_before);
}

TEST(Neighbors, OperatorsRefuseAListWithoutDistances) {
  // A list restored from a checkpoint keeps only its indices: an operator
  // that reads the stored distances must say so, not read past the end.
  Particles p;
  p.add(Kind::Fluid, Role::Fluid, Vec2(0, 0), Vec2::Zero(), 1000, -1);
  p.add(Kind::Fluid, Role::Fluid, Vec2(0.01, 0), Vec2::Zero(), 1000, -1);
  const auto kc = latticeConstants(KernelType::Linear, 0.01, 0.031, 0.031);
  CellGrid g;
  NeighborList nb;
  findNeighbors(p.pos, 0.033, g, nb);
  std::vector<double> nd;
  EXPECT_NO_THROW(numberDensity(p, nb, kc, nd));
  EXPECT_NEAR(nd[0], weight(KernelType::Linear, 0.01, 0.031), 1e-15);
  nb.dist.clear();
  EXPECT_THROW(numberDensity(p, nb, kc, nd), std::logic_error);
  std::vector<double> div;
  EXPECT_THROW(velocityDivergence(p, nb, kc, Vec2::Zero(), 0.0, div), std::logic_error);
  EXPECT_THROW(numberDensityRate(p, nb, kc, Vec2::Zero(), 0.0, div), std::logic_error);
}

TEST(Particles, PermuteFluidKeepsIndexedParticlesAndIds) {
  Particles p;
  p.add(Kind::Wall, Role::Boundary, Vec2(0, 0), Vec2::Zero(), 1000, 0);
  p.add(Kind::Dummy, Role::Dummy, Vec2(0, -1), Vec2::Zero(), 1000, 0);
  for (int i = 0; i < 5; ++i) p.add(Kind::Fluid, Role::Fluid, Vec2(4 - i, 1), Vec2(i, 0), 1000, -1);
  EXPECT_THROW(p.add(Kind::Wall, Role::Boundary, Vec2(9, 9), Vec2::Zero(), 1000, 0), std::logic_error);
  p.permuteFluid({4, 3, 2, 1, 0});
  EXPECT_EQ(p.kind[0], Kind::Wall);
  EXPECT_EQ(p.id[1], 1);
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(p.pos[2 + i].x(), i, 0.0);
    EXPECT_EQ(p.id[2 + i], 6 - i);
    EXPECT_NEAR(p.vel[2 + i].x(), 4 - i, 0.0);
  }
}

namespace {

// A block of nx x ny fluid particles inside three layers of wall on the
// sides and bottom (open top), spacing l0, fluid origin at (0, 0).
Particles box(int nx, int ny, double l0) {
  Particles p;
  for (bool fluid : {false, true})  // walls first: indexed particles precede the free fluid
    for (int j = -3; j < ny; ++j)
      for (int i = -3; i < nx + 3; ++i)
        if (fluid == (i >= 0 && i < nx && j >= 0))
          p.add(fluid ? Kind::Fluid : Kind::Wall, fluid ? Role::Fluid : Role::Boundary, Vec2(i * l0, j * l0),
                Vec2::Zero(), 1000.0, -1);
  return p;
}

/// box() with its fluid jittered by +-0.2 l0 (in x and y, or in x only)
/// and moving at a uniform 0.5 m/s in x.
Particles jitteredBox(int nx, int ny, double l0, unsigned seed, bool x_only) {
  auto p = box(nx, ny, l0);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.2 * l0, 0.2 * l0);
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == Kind::Fluid) {
      p.pos[i].x() += jitter(rng);
      if (!x_only) p.pos[i].y() += jitter(rng);
      p.vel[i] = Vec2(0.5, 0.0);
    }
  return p;
}

/// One shift with solver.shifting on (default C = 0.04): dr_i in `dr`,
/// the largest |dr_i| returned.
double shiftOnce(Particles& p, const NeighborList& nb, const KernelConstants& kc, double dt, std::vector<Vec2>& dr) {
  ShiftingSettings on;
  on.enabled = true;
  return shiftParticles(p, nb, kc, on, dt, dr);
}

/// dr of one shift of a copy of `p` with `s` switched on (dt = 2e-3 s).
std::vector<Vec2> shiftedCopy(Particles p, const NeighborList& nb, const KernelConstants& kc, ShiftingSettings s) {
  s.enabled = true;
  std::vector<Vec2> dr;
  shiftParticles(p, nb, kc, s, 2e-3, dr);
  return dr;
}

/// Neighbours within re_n, number density and the eq 13 flags (beta 0.97).
void flagFreeSurface(Particles& p, const KernelConstants& kc, NeighborList& nb) {
  CellGrid g;
  findNeighbors(p.pos, kc.re_n, g, nb);
  std::vector<double> nd;
  numberDensity(p, nb, kc, nd);
  p.number_density = nd;
  markFreeSurface(p, nb, kc, 0.97, 0.0);
}

double interiorDensitySpread(const Particles& p, const KernelConstants& kc, double l0, int nx, int ny) {
  CellGrid g;
  NeighborList nb;
  findNeighbors(p.pos, kc.re_n, g, nb);
  std::vector<double> nd;
  numberDensity(p, nb, kc, nd);
  double s = 0.0, s2 = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2 x = p.pos[i] / l0;
    if (p.kind[i] != Kind::Fluid || x.x() < 4 || x.x() > nx - 5 || x.y() < 4 || x.y() > ny - 5) continue;
    s += nd[i];
    s2 += nd[i] * nd[i];
    ++n;
  }
  const double m = s / n;
  return std::sqrt(std::max(0.0, s2 / n - m * m)) / kc.n0;
}

}  // namespace

TEST(Shifting, RegularLatticeInteriorStaysPutAndOffByDefault) {
  // By symmetry sum_j (rbar/r)^2 n_ij = 0 inside a full lattice; a uniform
  // velocity has no gradient, so nothing changes there. Off (the default):
  // nothing moves anywhere.
  const double l0 = 0.01;
  auto p = box(20, 20, l0);
  for (auto& v : p.vel) v = Vec2(0.5, 0.0);
  const auto kc = latticeConstants(KernelType::Linear, l0, 3.1 * l0, 3.1 * l0);
  CellGrid g;
  NeighborList nb;
  findNeighbors(p.pos, kc.re_n, g, nb);
  std::vector<Vec2> dr;
  ShiftingSettings off;
  const auto before = p.pos;
  EXPECT_EQ(shiftParticles(p, nb, kc, off, 1e-3, dr), 0.0);
  EXPECT_EQ(p.pos, before);
  shiftOnce(p, nb, kc, 1e-3, dr);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2 x = before[i] / l0;
    if (p.kind[i] != Kind::Fluid) {
      EXPECT_EQ(p.pos[i], before[i]);  // walls are not shifted
    } else if (x.x() >= 3 && x.x() <= 16 && x.y() >= 3 && x.y() <= 14) {
      EXPECT_LT(dr[i].norm(), 1e-15);
      EXPECT_NEAR((p.vel[i] - Vec2(0.5, 0.0)).norm(), 0.0, 1e-12);
    }
  }
}

TEST(Shifting, RegularisesADisorderedCloud) {
  // Xu et al.'s purpose: a jittered cloud (+-0.2 l0) moving at a uniform
  // 0.5 m/s, dt = 2e-3 s (alpha = 0.1 l0), C = 0.04, shifted 30 times: the
  // spread of the interior number density (std / n0) must fall at least
  // by a third (measured 0.021 -> 0.0115). Shifting the wrong way clusters
  // the particles and raises it.
  const double l0 = 0.01;
  const int nx = 24, ny = 24;
  auto p = jitteredBox(nx, ny, l0, 11, false);
  const auto kc = latticeConstants(KernelType::Linear, l0, 3.1 * l0, 3.1 * l0);
  const double before = interiorDensitySpread(p, kc, l0, nx, ny);
  std::vector<Vec2> dr;
  for (int it = 0; it < 30; ++it) {
    CellGrid g;
    NeighborList nb;
    findNeighbors(p.pos, kc.re_n, g, nb);
    const double largest = shiftOnce(p, nb, kc, 2e-3, dr);
    EXPECT_LT(largest, 0.2 * l0);
  }
  const double after = interiorDensitySpread(p, kc, l0, nx, ny);
  std::printf("  interior number-density spread: %.4f -> %.4f of n0\n", before, after);
  EXPECT_LT(after, 0.67 * before);
}

TEST(Shifting, FreeSurfaceParticlesAreNotShifted) {
  // A flat surface (the top row, flagged by eq 13) over a cloud jittered in
  // x: the surface row must not move (the sum would lift it out of the
  // water), the row below it must (its neighbours are unbalanced too).
  const double l0 = 0.01;
  const int nx = 30, ny = 12;
  auto p = jitteredBox(nx, ny, l0, 5, true);
  const auto kc = latticeConstants(KernelType::Linear, l0, 3.1 * l0, 3.1 * l0);
  NeighborList nb;
  flagFreeSurface(p, kc, nb);
  std::vector<Vec2> dr;
  shiftOnce(p, nb, kc, 2e-3, dr);
  int top = 0, below = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double x = p.pos[i].x() / l0, y = p.pos[i].y() / l0;
    if (p.kind[i] != Kind::Fluid || x < 4 || x > nx - 5) continue;
    if (y > ny - 1.5) {
      ASSERT_TRUE(p.free_surface[i]);
      EXPECT_EQ(dr[i], Vec2::Zero());
      ++top;
    } else if (!p.free_surface[i] && y > ny - 4.5) {
      EXPECT_GT(dr[i].norm(), 0.0);
      ++below;
    }
  }
  EXPECT_GT(top, 15);
  EXPECT_GT(below, 15);
}

TEST(Shifting, VelocityFollowsTheShiftByTaylor) {
  // u = (a y, 0) on the jittered cloud: after the shift the velocity is the
  // field's at the new position, u(x + dr), to within the eq 4 gradient's
  // error on a disordered cloud (asserted: the remaining error below 30 %
  // of a |dr_y|, the change the field asks for).
  const double l0 = 0.01, a = 20.0;
  const int nx = 24, ny = 24;
  auto p = jitteredBox(nx, ny, l0, 3, false);
  for (std::size_t i = 0; i < p.size(); ++i) p.vel[i] = Vec2(a * p.pos[i].y(), 0.0);  // walls too: one field
  const auto kc = latticeConstants(KernelType::Linear, l0, 3.1 * l0, 3.1 * l0);
  CellGrid g;
  NeighborList nb;
  findNeighbors(p.pos, kc.re_n, g, nb);
  std::vector<Vec2> dr;
  shiftOnce(p, nb, kc, 2e-3, dr);
  double err = 0.0, change = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2 x = p.pos[i] / l0;
    if (p.kind[i] != Kind::Fluid || x.x() < 4 || x.x() > nx - 5 || x.y() < 4 || x.y() > ny - 5) continue;
    err += std::abs(p.vel[i].x() - a * p.pos[i].y());
    change += std::abs(a * dr[i].y());
  }
  EXPECT_GT(change, 0.0);
  EXPECT_LT(err, 0.3 * change);
}

TEST(Shifting, SurfaceBandIsLiftedTowardTheSurfaceOrLeftAlone) {
  // A still lattice under a flat surface (the top row, flagged by eq 13),
  // moving at a uniform 0.5 m/s. Inside, the sum vanishes by symmetry
  // (RegularLatticeInteriorStaysPutAndOffByDefault). The particles with a
  // free-surface neighbour (the band) miss the neighbours above the surface,
  // so their sum points straight up: the full shift lifts them toward the
  // surface, every step, on an ordered lattice too (the band is a row wider
  // than the layer that misses neighbours, whose sum is zero as inside).
  // surface_band = false:
  // the band is not shifted; deeper particles get the same shift either way.
  const double l0 = 0.01;
  const int nx = 30, ny = 12;
  auto p = box(nx, ny, l0);
  for (auto& v : p.vel) v = Vec2(0.5, 0.0);
  const auto kc = latticeConstants(KernelType::Linear, l0, 3.1 * l0, 3.1 * l0);
  NeighborList nb;
  flagFreeSurface(p, kc, nb);
  std::vector<char> band(p.size(), 0);
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t k = nb.begin(i); k < nb.end(i); ++k) {
      const auto j = nb.index[k];
      if (p.kind[i] == Kind::Fluid && !p.free_surface[i] && p.kind[j] == Kind::Fluid && p.free_surface[j] &&
          (p.pos[i] - p.pos[j]).norm() < kc.re_n)
        band[i] = 1;
    }
  ShiftingSettings without_band;
  without_band.surface_band = false;
  const auto full = shiftedCopy(p, nb, kc, ShiftingSettings{}), without = shiftedCopy(p, nb, kc, without_band);
  int n_band = 0, n_lifted = 0, n_deep = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double x = p.pos[i].x() / l0;
    if (p.kind[i] != Kind::Fluid || p.free_surface[i] || x < 4 || x > nx - 5) continue;
    if (band[i]) {
      EXPECT_GT(full[i].y(), -1e-12 * l0) << "band particle at y = " << p.pos[i].y() / l0 << " l0";
      EXPECT_LT(std::abs(full[i].x()), 1e-12 * l0);
      n_lifted += full[i].y() > 1e-3 * l0;
      EXPECT_EQ(without[i], Vec2::Zero());
      ++n_band;
    } else {
      EXPECT_EQ(without[i], full[i]);
      ++n_deep;
    }
  }
  EXPECT_GT(n_lifted, 15);  // at least the row under the flagged surface, x in [4, nx - 5]
  EXPECT_GT(n_band, n_lifted);
  EXPECT_GT(n_deep, 30);
}

TEST(Shifting, LocalSpeedLeavesWaterAtRestAlone) {
  // solver.shifting_local_speed (Lind et al. 2012's D ~ |u_i| dt): on the
  // jittered cloud with its left half at rest and its right half at the
  // fastest speed, the resting particles are not shifted and the moving
  // ones get Xu's u_max dt shift exactly (their |u_i| is u_max).
  const double l0 = 0.01;
  const int nx = 24, ny = 24;
  auto p = jitteredBox(nx, ny, l0, 7, false);
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == Kind::Fluid && p.pos[i].x() < 0.5 * nx * l0) p.vel[i] = Vec2::Zero();
  const auto kc = latticeConstants(KernelType::Linear, l0, 3.1 * l0, 3.1 * l0);
  CellGrid g;
  NeighborList nb;
  findNeighbors(p.pos, kc.re_n, g, nb);
  ShiftingSettings local_speed;
  local_speed.local_speed = true;
  const auto global = shiftedCopy(p, nb, kc, ShiftingSettings{}), local = shiftedCopy(p, nb, kc, local_speed);
  int resting = 0, moving = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != Kind::Fluid) continue;
    if (p.vel[i] == Vec2::Zero()) {
      EXPECT_EQ(local[i], Vec2::Zero());
      resting += global[i].norm() > 0.0;  // Xu's shift moves them
    } else {
      EXPECT_EQ(local[i], global[i]);
      ++moving;
    }
  }
  EXPECT_GT(resting, 100);
  EXPECT_GT(moving, 100);
}
