// The corrected pressure gradient and dynamic stabilisation
// (core/stabilization.hpp): the corrected gradient is exact for a linear
// field on any non-degenerate neighbourhood, which eq 4 is not; the
// stabilisation parts close pairs to d_DS in one step and conserves
// momentum.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "core/kernel.hpp"
#include "core/neighbors.hpp"
#include "core/operators.hpp"
#include "core/stabilization.hpp"
#include "particle_support.hpp"

using namespace mps2d;

namespace {

constexpr double kL0 = 0.01;
constexpr double kRho = 1000.0, kG = 9.81;

using mps2d::testing::neighbours;

/// A deterministic number in [-1, 1) (a 64-bit LCG): the jitter is the same
/// on every machine.
double jitter(std::uint64_t& state) {
  state = state * 6364136223846793005ULL + 1442695040888963407ULL;
  return static_cast<double>(state >> 11) / static_cast<double>(1ULL << 52) - 1.0;
}

/// An nx x ny fluid lattice of spacing l0, each point moved by up to
/// `amplitude` l0 in x and y; rows below `dummy_rows` are dummies (added
/// first, as Particles requires indexed particles first).
Particles cloud(int nx, int ny, double amplitude, int dummy_rows = 0) {
  Particles p;
  std::uint64_t s = 12345;
  for (int pass = 0; pass < 2; ++pass)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const bool dummy = j < dummy_rows;
        if (dummy != (pass == 0)) continue;
        Vec2 x(i * kL0, j * kL0);
        if (!dummy) x += amplitude * kL0 * Vec2(jitter(s), jitter(s));
        if (dummy)
          p.add(Kind::Dummy, Role::Dummy, x, Vec2::Zero(), kRho, -1);
        else
          p.add(Kind::Fluid, Role::Fluid, x, Vec2::Zero(), kRho, -1);
      }
  return p;
}

/// A linear field P = a.r + 5000 Pa, a = (3000, -2000) Pa/m, on a 16 x 16
/// lattice jittered by up to 0.2 l0, with its list and kernel constants
/// (linear kernel, re = 3.1 l0).
struct LinearCloud {
  Particles p;
  KernelConstants kc;
  NeighborList nb;
  Vec2 a;
};

LinearCloud linearCloud() {
  LinearCloud c{cloud(16, 16, 0.2), latticeConstants(KernelType::Linear, kL0, 3.1 * kL0, 3.1 * kL0), {},
                Vec2(3000.0, -2000.0)};
  c.nb = neighbours(c.p, 3.3 * kL0);
  for (std::size_t i = 0; i < c.p.size(); ++i) c.p.pressure[i] = c.a.dot(c.p.pos[i]) + 5000.0;
  return c;
}

}  // namespace

// A linear field P = a.r + b on a lattice jittered by up to 0.2 l0: the
// corrected gradient gives a exactly (the moment matrix inverts the
// neighbourhood's anisotropy); eq 4 in its minimum form does not, which is
// the truncation error the correction removes. Expected (3000, -2000) Pa/m;
// tolerance 1e-9 |a| for the corrected form (round-off), and the minimum
// form must be off by more than 1 % somewhere (it is off by several per
// cent on such a cloud: a test that would pass for the uncorrected form
// would not show the correction is there).
TEST(CorrectedGradient, LinearFieldOnAJitteredCloudIsExact) {
  const auto [p, kc, nb, a] = linearCloud();
  std::vector<Vec2> corr, minimum;
  const DummyPressure none{false, Vec2(0, -kG)};
  correctedPressureGradient(p, nb, kc, Role::Fluid, none, 0.0, corr);
  pressureGradient(p, nb, kc, Role::Fluid, none, minimum);
  int checked = 0;
  double worst_minimum = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2 x = p.pos[i] / kL0;
    if (x.x() < 4 || x.x() > 11 || x.y() < 4 || x.y() > 11) continue;  // full neighbourhoods only
    EXPECT_NEAR(corr[i].x(), a.x(), 1e-9 * a.norm()) << "particle " << i;
    EXPECT_NEAR(corr[i].y(), a.y(), 1e-9 * a.norm()) << "particle " << i;
    worst_minimum = std::max(worst_minimum, (minimum[i] - a).norm() / a.norm());
    ++checked;
  }
  EXPECT_GT(checked, 40);
  EXPECT_GT(worst_minimum, 0.01);
}

// Hydrostatic water P = rho g (h - y), h at the top row, over two rows of
// Neumann dummies, on the regular lattice: the corrected gradient gives
// (0, -rho g) on every fluid particle, the top (free-surface, P = 0) row and
// the rows within re_n of it included, whose neighbourhoods are cut in half.
// Eq 4 (minimum form) is exact only where the stencil is full; on the top
// row it is not (there P_min = P_i and every pair pushes up, the cut
// stencil's excess). Tolerance 1e-9 rho g.
TEST(CorrectedGradient, HydrostaticToTheSurfaceOverNeumannDummies) {
  const int nx = 15, ny = 10;
  auto p = cloud(nx, ny, 0.0, 2);
  const auto kc = latticeConstants(KernelType::Linear, kL0, 3.1 * kL0, 3.1 * kL0);
  const auto nb = neighbours(p, 3.3 * kL0);
  const double h = (ny - 1) * kL0;
  for (std::size_t i = 0; i < p.size(); ++i)
    p.pressure[i] = p.role[i] == Role::Dummy ? 0.0 : kRho * kG * (h - p.pos[i].y());
  std::vector<Vec2> corr, minimum;
  const DummyPressure neumann{true, Vec2(0, -kG)};
  correctedPressureGradient(p, nb, kc, Role::Fluid, neumann, 0.0, corr);
  pressureGradient(p, nb, kc, Role::Fluid, neumann, minimum);
  int top = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.role[i] != Role::Fluid) {
      EXPECT_EQ(corr[i], Vec2::Zero());
      continue;
    }
    const double x = p.pos[i].x() / kL0;
    if (x < 4 || x > 10) continue;  // the side edges are cut too; the middle columns
    EXPECT_NEAR(corr[i].x(), 0.0, 1e-9 * kRho * kG) << "at y = " << p.pos[i].y();
    EXPECT_NEAR(corr[i].y(), -kRho * kG, 1e-9 * kRho * kG) << "at y = " << p.pos[i].y();
    if (std::abs(p.pos[i].y() - h) < 1e-12) {
      EXPECT_GT(std::abs(minimum[i].y() + kRho * kG), 0.1 * kRho * kG) << "eq 4 on the cut top row";
      ++top;
    }
  }
  EXPECT_EQ(top, 7);
}

// Three particles on a line along x (a splash filament): the moment matrix
// has no y row (det = 0), so C_i falls back to the isotropic (d n0/n_i) I.
// Middle particle at 0, neighbours at -l0 (P = 100) and +l0 (P = 300),
// P_i = 200: the sum is (1/l0) w(l0) (100 + 100) along x and n_i = 2 w(l0),
// so grad = 2/(2 w) * 200 w / l0 = 200/l0 Pa/m along x, 0 along y (the exact
// slope, 100 Pa per l0, doubled by the isotropic d = 2 of a neighbourhood
// that has only one dimension). Tolerance 1e-9.
TEST(CorrectedGradient, DegenerateNeighbourhoodFallsBackToIsotropic) {
  Particles p;
  const double P[3] = {100.0, 200.0, 300.0};
  for (int k = 0; k < 3; ++k) {
    p.add(Kind::Fluid, Role::Fluid, Vec2((k - 1) * kL0, 0.0), Vec2::Zero(), kRho, -1);
    p.pressure.back() = P[k];
  }
  const auto kc = latticeConstants(KernelType::Linear, kL0, 3.1 * kL0, 3.1 * kL0);
  const auto nb = neighbours(p, 3.3 * kL0);
  std::vector<Vec2> g;
  correctedPressureGradient(p, nb, kc, Role::Fluid, DummyPressure{false, Vec2(0, -kG)}, 0.0, g);
  std::size_t mid = 0;
  for (std::size_t i = 0; i < 3; ++i)
    if (std::abs(p.pos[i].x()) < 1e-12) mid = i;
  EXPECT_NEAR(g[mid].x(), 200.0 / kL0, 1e-9 * 200.0 / kL0);
  EXPECT_NEAR(g[mid].y(), 0.0, 1e-9);
}

namespace {
mps2d::testing::Pair pair(const Vec2& xi, const Vec2& vi, double rho_i, const Vec2& xj, const Vec2& vj, double rho_j,
                          Role role_j = Role::Fluid) {
  return mps2d::testing::pair(xi, vi, rho_i, xj, vj, rho_j, role_j, 3.3 * kL0);
}
}  // namespace

// Two water particles 0.7 l0 apart along (cos 30, sin 30), at rest, d_DS =
// 0.9 l0, dt = 1 ms: the pair needs a relative normal velocity of
// 0.2 l0/dt = 2 m/s, 1 m/s each (equal masses), and its positions move by
// dt times that. Unequal masses (1000 and 500) conserve momentum, the
// lighter one taking two thirds; the tangential velocity is untouched.
// Tolerance 1e-12 m/s.
TEST(DynamicStabilization, PartsAClosePairToDdsInOneStep) {
  const double dt = 1e-3, d = 0.9 * kL0;
  const Vec2 e(std::sqrt(3.0) / 2, 0.5), t(-0.5, std::sqrt(3.0) / 2);
  auto q = pair(Vec2(0, 0), Vec2::Zero(), kRho, 0.7 * kL0 * e, Vec2::Zero(), kRho);
  EXPECT_EQ(dynamicStabilization(q.p, q.nb, d, dt), 2u);
  EXPECT_NEAR((q.p.vel[1] - q.p.vel[0]).dot(e), 0.2 * kL0 / dt, 1e-12);
  EXPECT_NEAR(q.p.vel[0].dot(e), -0.1 * kL0 / dt, 1e-12);
  EXPECT_NEAR((q.p.pos[1] - q.p.pos[0]).norm(), 0.7 * kL0 + 0.2 * kL0, 1e-15);

  const Vec2 vi(0.3, -0.2), vj(-0.1, 0.4);
  auto u = pair(Vec2(0, 0), vi, 1000.0, 0.7 * kL0 * e, vj, 500.0);
  dynamicStabilization(u.p, u.nb, d, dt);
  const Vec2 dvi = u.p.vel[0] - vi, dvj = u.p.vel[1] - vj;
  EXPECT_NEAR((1000.0 * dvi + 500.0 * dvj).norm(), 0.0, 1e-9);
  EXPECT_NEAR((u.p.vel[1] - u.p.vel[0]).dot(e), 0.2 * kL0 / dt, 1e-12);
  EXPECT_NEAR(dvi.dot(t), 0.0, 1e-12);
  EXPECT_NEAR(dvj.dot(t), 0.0, 1e-12);
}

// Untouched: a pair beyond d_DS (0.95 l0, approaching), and a pair inside it
// that already separates faster than (d_DS - r)/dt. A wall partner does not
// move and the fluid particle takes the whole change; a dummy is ignored.
TEST(DynamicStabilization, OnlyPairsThatWouldStayTooCloseAreChanged) {
  const double dt = 1e-3, d = 0.9 * kL0;
  auto far = pair(Vec2(0, 0), Vec2(1, 0), kRho, Vec2(0.95 * kL0, 0), Vec2(-1, 0), kRho);
  EXPECT_EQ(dynamicStabilization(far.p, far.nb, d, dt), 0u);
  EXPECT_EQ(far.p.vel[0], Vec2(1, 0));
  auto fast = pair(Vec2(0, 0), Vec2(-1.5, 0), kRho, Vec2(0.7 * kL0, 0), Vec2(1.5, 0), kRho);  // separating at 3 > 2 m/s
  EXPECT_EQ(dynamicStabilization(fast.p, fast.nb, d, dt), 0u);
  EXPECT_EQ(fast.p.vel[1], Vec2(1.5, 0));
  auto wall = pair(Vec2(0, 0.7 * kL0), Vec2(0.4, -1.0), kRho, Vec2(0, 0), Vec2::Zero(), kRho, Role::Boundary);
  EXPECT_EQ(dynamicStabilization(wall.p, wall.nb, d, dt), 1u);
  EXPECT_NEAR(wall.p.vel[1].y(), 0.2 * kL0 / dt, 1e-12);  // from -1 m/s approaching to +2 m/s away
  EXPECT_NEAR(wall.p.vel[1].x(), 0.4, 1e-14);
  EXPECT_EQ(wall.p.vel[0], Vec2::Zero());
  auto dummy = pair(Vec2(0, 0.7 * kL0), Vec2(0.4, -1.0), kRho, Vec2(0, 0), Vec2::Zero(), kRho, Role::Dummy);
  EXPECT_EQ(dynamicStabilization(dummy.p, dummy.nb, d, dt), 0u);
}

TEST(GradientForm, NamesRoundTripAndUnknownIsRefused) {
  for (const auto& n : gradientFormNames()) EXPECT_EQ(gradientFormName(gradientFormFromName(n)), n);
  EXPECT_THROW(gradientFormFromName("corected"), std::invalid_argument);
}

// solver.gradient_minimum_weight: what the weight adds is that weight times
// the part the minimum form adds to plain eq 4, (d/n0) (P_i - P_min) sum r w / r^2.
// On the jittered cloud of the first test (where that part is not zero)
// with a linear field, [corrected, weight 0.4] - [corrected, weight 0] must
// equal 0.4 ([minimum form] - [plain eq 4]). Tolerance 1e-9 |a|.
TEST(CorrectedGradient, MinimumWeightAddsThatShareOfTheMinimumFormsRepulsion) {
  const auto [p, kc, nb, a] = linearCloud();
  std::vector<Vec2> c0, c4, minimum, plain;
  const DummyPressure none{false, Vec2(0, -kG)};
  correctedPressureGradient(p, nb, kc, Role::Fluid, none, 0.0, c0);
  correctedPressureGradient(p, nb, kc, Role::Fluid, none, 0.4, c4);
  pressureGradient(p, nb, kc, Role::Fluid, none, minimum);
  gradient(p, nb, kc, p.pressure, plain);
  double largest = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2 expected = 0.4 * (minimum[i] - plain[i]);
    EXPECT_NEAR((c4[i] - c0[i] - expected).norm(), 0.0, 1e-9 * a.norm()) << "particle " << i;
    largest = std::max(largest, expected.norm());
  }
  EXPECT_GT(largest, 0.01 * a.norm());  // the part is there to be tested
}
