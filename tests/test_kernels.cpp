// Unit tests of the kernels the step (Fig. 4, core/simulation.cpp) runs on,
// each against an exact answer:
//  - the minimum-pressure gradient of eq 4 (pressureGradient, used in the
//    correction of eq 10), with and without Neumann dummies;
//  - the velocity divergence of the Tanaka-Masunaga source (velocityDivergence);
//  - Koshizuka's collision model (collide);
//  - the free-surface test of eq 13 (markFreeSurface) and its neighbour-count
//    criterion;
//  - the viscous Laplacian of eq 6 (velocityLaplacian, the nu lap u of eq 8).
//
// Why a full square lattice gives exact answers: for every lattice vector r
// in the stencil, its images under the square's symmetry group (x -> -x,
// y -> -y, x <-> y) are in the stencil with the same weight, so
//   sum w r/r^2 = 0,   sum w r r^T / r^2 = (n0/d) I,   sum w x^2 = sum w y^2 = lambda n0_lap / 2
// (n0 and lambda of eqs 5, 7 are taken on the same lattice by
// latticeConstants). Hence eq 4 reproduces the gradient of a linear field,
// the divergence model the divergence of a linear velocity field, and eq 6
// the Laplacian of a quadratic field, with factor exactly 1: tolerances are
// round-off (sums of ~30 terms, stated per test).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <vector>

#include "core/collision.hpp"
#include "core/kernel.hpp"
#include "core/neighbors.hpp"
#include "core/operators.hpp"
#include "particle_support.hpp"

using namespace mps2d;

namespace {

constexpr double kL0 = 0.01;
constexpr double kRho = 1000.0, kG = 9.81;

/// An nx x ny lattice of spacing l0 with the lower-left point at the origin;
/// `role(i, j)` gives each point's role (Kind follows the role). Indexed
/// particles (walls, dummies) are added first, as Particles requires; the
/// index of lattice point (i, j) is returned through `at`.
struct Lattice {
  Particles p;
  std::vector<std::size_t> at;  // (j * nx + i) -> particle index
  int nx = 0, ny = 0;
  std::size_t operator()(int i, int j) const { return at[static_cast<std::size_t>(j * nx + i)]; }
  Vec2 pos(int i, int j) const { return Vec2(i * kL0, j * kL0); }
};

Lattice lattice(int nx, int ny, const std::function<Role(int, int)>& role = nullptr) {
  Lattice L;
  L.nx = nx;
  L.ny = ny;
  L.at.assign(static_cast<std::size_t>(nx * ny), 0);
  for (int pass = 0; pass < 2; ++pass)  // pass 0: indexed particles, pass 1: fluid
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const Role r = role ? role(i, j) : Role::Fluid;
        if ((r == Role::Fluid) != (pass == 1)) continue;
        const Kind k = r == Role::Fluid ? Kind::Fluid : r == Role::Boundary ? Kind::Wall : Kind::Dummy;
        L.at[static_cast<std::size_t>(j * nx + i)] = L.p.add(k, r, L.pos(i, j), Vec2::Zero(), kRho, -1);
      }
  return L;
}

using mps2d::testing::neighbours;

// ---------------------------------------------------------------------------
// Minimum-pressure gradient (eq 4 with P_j - P_i replaced by P_j - P_min,
// P_min over i and its neighbours within re_n).

class MinPressureGradient : public ::testing::TestWithParam<KernelType> {};

// A linear field P = a.r + b on a full lattice: the P_min shift multiplies
// sum w r/r^2 = 0, so eq 4 gives a exactly. Expected: (3000, -2000) Pa/m.
// Tolerance 1e-9 |a| (each term is ~6e3 Pa/m; their round-off is ~1e-12 of that).
TEST_P(MinPressureGradient, LinearFieldOnFullLatticeIsExact) {
  auto L = lattice(15, 15);
  const auto kc = latticeConstants(GetParam(), kL0, 2.1 * kL0, 3.1 * kL0);
  const auto nb = neighbours(L.p, 3.3 * kL0);
  const Vec2 a(3000.0, -2000.0);
  for (std::size_t i = 0; i < L.p.size(); ++i) L.p.pressure[i] = a.dot(L.p.pos[i]) + 5000.0;
  std::vector<Vec2> grad;
  pressureGradient(L.p, nb, kc, Role::Fluid, DummyPressure{false, Vec2(0, -kG)}, grad);
  // Every particle at least re_n from the lattice's edge has a full stencil.
  int checked = 0;
  for (int j = 3; j < 12; ++j)
    for (int i = 3; i < 12; ++i) {
      const Vec2 g = grad[L(i, j)];
      EXPECT_NEAR(g.x(), a.x(), 1e-9 * a.norm()) << "at (" << i << ", " << j << ")";
      EXPECT_NEAR(g.y(), a.y(), 1e-9 * a.norm()) << "at (" << i << ", " << j << ")";
      ++checked;
    }
  EXPECT_EQ(checked, 81);
}

// Hydrostatic water P = rho g (h - y) over Neumann dummies (the bottom two
// lattice rows): a dummy j seen from i carries P_i + rho (g - a_j).(r_j - r_i),
// which is the same linear field, so the fluid row right above the dummies
// has a full stencil and eq 4 gives grad P = (0, -rho g) exactly, i.e. the
// correction -dt/rho grad P cancels gravity's dt g (what still water needs).
// With a dummy acceleration a_j = (a, 0) (a tank accelerating along x) the
// wall condition is dP/dn = rho (g - a).n and the field that satisfies it is
// P = rho g (h - y) - rho a x: again exact, grad P = (-rho a, -rho g).
// Tolerance 1e-9 rho g.
TEST_P(MinPressureGradient, NeumannDummiesCompleteTheStencilAtTheWall) {
  const auto role = [](int, int j) { return j < 2 ? Role::Dummy : Role::Fluid; };
  const auto kc = latticeConstants(GetParam(), kL0, 2.1 * kL0, 3.1 * kL0);
  const double h = 0.2;
  for (const double ax : {0.0, 3.0}) {
    auto L = lattice(15, 10, role);
    const auto nb = neighbours(L.p, 3.3 * kL0);
    for (std::size_t i = 0; i < L.p.size(); ++i) {
      L.p.pressure[i] = L.p.role[i] == Role::Dummy ? 0.0 : kRho * kG * (h - L.p.pos[i].y()) - kRho * ax * L.p.pos[i].x();
      if (L.p.role[i] == Role::Dummy) L.p.acc[i] = Vec2(ax, 0.0);
    }
    std::vector<Vec2> grad;
    pressureGradient(L.p, nb, kc, Role::Fluid, DummyPressure{true, Vec2(0, -kG)}, grad);
    for (int i = 3; i < 12; ++i) {
      const Vec2 g = grad[L(i, 2)];  // first fluid row, next to the dummies
      EXPECT_NEAR(g.x(), -kRho * ax, 1e-9 * kRho * kG) << "a = " << ax << ", column " << i;
      EXPECT_NEAR(g.y(), -kRho * kG, 1e-9 * kRho * kG) << "a = " << ax << ", column " << i;
    }
    // Dummies are not corrected: their entries are zero.
    EXPECT_EQ(grad[L(7, 0)], Vec2::Zero());
  }
}

INSTANTIATE_TEST_SUITE_P(Kernels, MinPressureGradient, ::testing::Values(KernelType::Linear, KernelType::Koshizuka));

// The bottom row of free water (no wall below) in the same hydrostatic
// field, linear kernel, re_n = 2.1 l0. The stencil of a particle there has
// rows dy = 0 (dx = +-1, +-2), dy = l0 (dx = 0, +-1) and dy = 2 l0 (dx = 0);
// P_min is the top one, P_i - 2 rho g l0. With P_j - P_min = rho g (2 l0 - dy)
// only the dy = l0 row contributes (the dy = 0 row is horizontal and the
// x parts cancel):
//   grad_y = (2/n0) rho g [w(l0) + 2 w(sqrt2 l0)/2] = (2/n0) rho g (w(l0) + w(sqrt2 l0)) > 0:
// every pair term is repulsive (the min form's point), so the unsupported
// bottom row is pushed down. Plain eq 4 (P_j - P_i) would instead give
//   -(2/n0) rho g (w(l0) + w(sqrt2 l0) + w(2 l0)).
// Tolerance 1e-9 rho g.
TEST(MinPressureGradientStencil, BottomRowOfUnsupportedWaterIsRepulsive) {
  auto L = lattice(15, 8);
  const auto kc = latticeConstants(KernelType::Linear, kL0, 2.1 * kL0, 3.1 * kL0);
  const auto nb = neighbours(L.p, 3.3 * kL0);
  for (std::size_t i = 0; i < L.p.size(); ++i) L.p.pressure[i] = kRho * kG * (0.08 - L.p.pos[i].y());
  std::vector<Vec2> grad;
  pressureGradient(L.p, nb, kc, Role::Fluid, DummyPressure{false, Vec2(0, -kG)}, grad);
  const auto w = [&](double r) { return weight(KernelType::Linear, r * kL0, kc.re_n); };
  const double expected = 2.0 / kc.n0 * kRho * kG * (w(1.0) + w(std::sqrt(2.0)));
  const Vec2 g = grad[L(7, 0)];
  EXPECT_NEAR(g.x(), 0.0, 1e-9 * kRho * kG);
  EXPECT_NEAR(g.y(), expected, 1e-9 * kRho * kG);
  EXPECT_GT(g.y(), 0.0);
  // The plain eq 4 on the same particle, for contrast (operators' gradient()).
  std::vector<Vec2> plain;
  gradient(L.p, nb, kc, L.p.pressure, plain);
  EXPECT_NEAR(plain[L(7, 0)].y(), -2.0 / kc.n0 * kRho * kG * (w(1.0) + w(std::sqrt(2.0)) + w(2.0)), 1e-9 * kRho * kG);
}

// The top row of a flat lattice (15 x 10, linear kernel, re_n = 3.1 l0 as
// the scenes) in the hydrostatic field P = rho g (h - y), h half a spacing
// above that row. Its stencil is the full one's lower half plus its own row:
// P_min is its own pressure, the row adds nothing (dy = 0), and the lower
// half carries exactly half of sum w dy^2/r^2 = n0/d, so eq 4 gives
//   grad_y = -rho g / 2
// (the one-sided shortfall that solver.surface_gradient = own_density
// addresses). With own_density the sum is divided by n_i instead of n0:
//   grad_y = -(rho g / 2) n0 / n_i,
// n_i the row's eq 5, (n0 + n_row)/2 with n_row the sum over the row itself
// (0.618 n0 here, so 0.809 of the gradient is restored). A lone particle over
// the water (n_i < n0/2) gets at most twice eq 4, and a particle that is
// not on the free surface is untouched, to the bit. Tolerance 1e-9 rho g.
TEST(MinPressureGradientStencil, SurfaceRowGetsHalfTheGradientAndOwnDensityScalesItByN0OverNi) {
  auto L = lattice(15, 10);
  const auto kc = latticeConstants(KernelType::Linear, kL0, 3.1 * kL0, 3.1 * kL0);
  const double h = 9.5 * kL0;
  L.p.add(Kind::Fluid, Role::Fluid, Vec2(7 * kL0, 11.5 * kL0), Vec2::Zero(), kRho, -1);  // a drop 2.5 l0 above the top row
  const std::size_t drop = L.p.size() - 1;
  const auto nb = neighbours(L.p, 3.3 * kL0);
  for (std::size_t i = 0; i < L.p.size(); ++i) L.p.pressure[i] = std::max(0.0, kRho * kG * (h - L.p.pos[i].y()));
  numberDensity(L.p, nb, kc, L.p.number_density);
  markFreeSurface(L.p, nb, kc, 0.97, 0.0);
  const std::size_t top = L(7, 9), deep = L(7, 4);
  ASSERT_TRUE(L.p.free_surface[top]);
  ASSERT_TRUE(L.p.free_surface[drop]);
  ASSERT_FALSE(L.p.free_surface[deep]);
  std::vector<Vec2> n0_form, own;
  pressureGradient(L.p, nb, kc, Role::Fluid, DummyPressure{false, Vec2(0, -kG)}, n0_form, false);
  pressureGradient(L.p, nb, kc, Role::Fluid, DummyPressure{false, Vec2(0, -kG)}, own, true);
  // The drop is within re_n of the top row's columns 6-8 only, so the row
  // is read at column 3, clear of it (and re_n from the lattice's side).
  const std::size_t row = L(3, 9);
  const double ni = L.p.number_density[row];
  std::printf("  top row: n_i / n0 = %.4f, eq 4: %.6f rho g, own density: %.6f rho g\n", ni / kc.n0,
              n0_form[row].y() / (kRho * kG), own[row].y() / (kRho * kG));
  const auto w = [&](double r) { return weight(KernelType::Linear, r * kL0, kc.re_n); };
  EXPECT_NEAR(ni, 0.5 * (kc.n0 + 2.0 * (w(1.0) + w(2.0) + w(3.0))), 1e-12 * kc.n0);
  EXPECT_NEAR(n0_form[row].y(), -0.5 * kRho * kG, 1e-9 * kRho * kG);
  EXPECT_NEAR(own[row].y(), -0.5 * kRho * kG * kc.n0 / ni, 1e-9 * kRho * kG);
  EXPECT_NEAR(own[row].x(), 0.0, 1e-9 * kRho * kG);
  ASSERT_LT(L.p.number_density[drop], 0.5 * kc.n0);
  EXPECT_NEAR(own[drop].y(), 2.0 * n0_form[drop].y(), 1e-9 * std::abs(n0_form[drop].y()));
  EXPECT_EQ(own[deep], n0_form[deep]);
}

// Three particles on a line, linear kernel, re_n = 2.1 l0, re_lap = 3.1 l0:
// i at 0 (P = 10), j at +l0 (P = 14), k at +2.5 l0 (P = 0). k is beyond re_n,
// so it enters neither the sum nor P_min: P_min = P_i = 10 and
//   grad_i = (d/n0) (14 - 10) w(l0) / l0  e_x.
// (If P_min were searched within re_lap it would be 0 and grad_i 3.5 times
// larger.) Seen from j, k is 1.5 l0 away (within re_n): P_min = 0 and
//   grad_j = (d/n0) [(10 - 0) w(l0) (-l0)/l0^2 + (0 - 0) ...] = -(d/n0) 10 w(l0)/l0 e_x.
// Tolerance: 1e-12 relative.
TEST(MinPressureGradientStencil, ThreeParticlesMinimumWithinReN) {
  Particles p;
  p.add(Kind::Fluid, Role::Fluid, Vec2(0, 0), Vec2::Zero(), kRho, -1);
  p.add(Kind::Fluid, Role::Fluid, Vec2(kL0, 0), Vec2::Zero(), kRho, -1);
  p.add(Kind::Fluid, Role::Fluid, Vec2(2.5 * kL0, 0), Vec2::Zero(), kRho, -1);
  p.pressure = {10.0, 14.0, 0.0};
  const auto kc = latticeConstants(KernelType::Linear, kL0, 2.1 * kL0, 3.1 * kL0);
  const auto nb = neighbours(p, 3.3 * kL0);
  ASSERT_EQ(nb.end(0) - nb.begin(0), 2u);  // k is in the list (within re_lap), so the radius test matters
  std::vector<Vec2> grad;
  pressureGradient(p, nb, kc, Role::Fluid, DummyPressure{false, Vec2(0, -kG)}, grad);
  const double w1 = (2.1 - 1.0) / 2.1;
  const double expected = 2.0 / kc.n0 * 4.0 * w1 / kL0;
  EXPECT_NEAR(grad[0].x(), expected, 1e-12 * expected);
  EXPECT_EQ(grad[0].y(), 0.0);
  const double expected_j = -2.0 / kc.n0 * 10.0 * w1 / kL0;
  EXPECT_NEAR(grad[1].x(), expected_j, 1e-12 * std::abs(expected_j));
  EXPECT_EQ(grad[1].y(), 0.0);
}

// A dummy behind a wall particle on the free surface is dry (P = 0), a wet
// one carries P_i + rho (g - a).(r_j - r_i). Fluid i at 0 (P = 10), fluid k
// at -l0 (P = 10), dummy j at +l0 (horizontal, so its wet value is P_i = 10).
// Wet: P_min = 10 and grad_i = 0. Dry: P_min = 0, and
//   grad_i = (d/n0) [(10 - 0) w(l0) (-l0)/l0^2 + (0 - 0) ...] = -(d/n0) 10 w(l0)/l0 e_x.
// Tolerance 1e-12 relative.
TEST(MinPressureGradientStencil, DryDummyCarriesZeroPressure) {
  Particles p;
  const auto b = p.add(Kind::Wall, Role::Boundary, Vec2(0.5, 0.5), Vec2::Zero(), kRho, 0);  // far away
  const auto j = p.add(Kind::Dummy, Role::Dummy, Vec2(kL0, 0), Vec2::Zero(), kRho, 0);
  const auto i = p.add(Kind::Fluid, Role::Fluid, Vec2(0, 0), Vec2::Zero(), kRho, -1);
  const auto k = p.add(Kind::Fluid, Role::Fluid, Vec2(-kL0, 0), Vec2::Zero(), kRho, -1);
  p.pressure[i] = p.pressure[k] = 10.0;
  p.boundary_of[j] = static_cast<std::int64_t>(b);
  const auto kc = latticeConstants(KernelType::Linear, kL0, 2.1 * kL0, 3.1 * kL0);
  const auto nb = neighbours(p, 3.3 * kL0);
  const DummyPressure dp{true, Vec2(0, -kG)};
  std::vector<Vec2> grad;
  pressureGradient(p, nb, kc, Role::Fluid, dp, grad);
  EXPECT_NEAR(grad[i].norm(), 0.0, 1e-9);
  p.free_surface[b] = 1;
  pressureGradient(p, nb, kc, Role::Fluid, dp, grad);
  const double expected = -2.0 / kc.n0 * 10.0 * (2.1 - 1.0) / 2.1 / kL0;
  EXPECT_NEAR(grad[i].x(), expected, 1e-12 * std::abs(expected));
  EXPECT_NEAR(grad[i].y(), 0.0, 1e-12 * std::abs(expected));
}

// A wet dummy above a particle extrapolates below zero: fluid i at 0
// (P = 10 Pa), fluid k at (-l0, 0) (P = 10), dummy j at (0, l0):
// P_j = 10 - rho g l0 = -88.1 Pa. With clip_negative the gradient sees
// P_j = 0, so P_min = 0 instead of -88.1 and
//   grad_i = (d/n0) (10 - P_min) w(l0) (-l0)/l0^2 e_x   (j contributes
//   (P_j - P_min) = 0 in both cases);
// a dummy below a particle (positive extrapolation) is the same either way.
// Tolerance 1e-12 relative.
TEST(MinPressureGradientStencil, ClippedDummyPressureIsNeverNegative) {
  Particles p;
  const auto j = p.add(Kind::Dummy, Role::Dummy, Vec2(0, kL0), Vec2::Zero(), kRho, 0);
  const auto below = p.add(Kind::Dummy, Role::Dummy, Vec2(0.5, 0.5 - kL0), Vec2::Zero(), kRho, 0);
  const auto i = p.add(Kind::Fluid, Role::Fluid, Vec2(0, 0), Vec2::Zero(), kRho, -1);
  const auto k = p.add(Kind::Fluid, Role::Fluid, Vec2(-kL0, 0), Vec2::Zero(), kRho, -1);
  const auto far = p.add(Kind::Fluid, Role::Fluid, Vec2(0.5, 0.5), Vec2::Zero(), kRho, -1);
  p.pressure[i] = p.pressure[k] = p.pressure[far] = 10.0;
  const DummyPressure plain{true, Vec2(0, -kG)}, clipped{true, Vec2(0, -kG), true};
  const double wet = 10.0 - kRho * kG * kL0;
  EXPECT_NEAR(plain.pressureOf(p, i, j), wet, 1e-12);
  EXPECT_EQ(clipped.pressureOf(p, i, j), 0.0);
  EXPECT_NEAR(clipped.pressureOf(p, far, below), 10.0 + kRho * kG * kL0, 1e-12);
  EXPECT_EQ(clipped.pressureOf(p, far, below), plain.pressureOf(p, far, below));
  // Eq 9's known term is the linear extrapolation either way.
  EXPECT_EQ(clipped.differenceFrom(p, i, j), plain.differenceFrom(p, i, j));
  const auto kc = latticeConstants(KernelType::Linear, kL0, 2.1 * kL0, 3.1 * kL0);
  const auto nb = neighbours(p, 3.3 * kL0);
  std::vector<Vec2> grad;
  const double w = (2.1 - 1.0) / 2.1;
  pressureGradient(p, nb, kc, Role::Fluid, plain, grad);
  const double unclipped = -2.0 / kc.n0 * (10.0 - wet) * w / kL0;
  EXPECT_NEAR(grad[i].x(), unclipped, 1e-12 * std::abs(unclipped));
  pressureGradient(p, nb, kc, Role::Fluid, clipped, grad);
  const double expected = -2.0 / kc.n0 * 10.0 * w / kL0;
  EXPECT_NEAR(grad[i].x(), expected, 1e-12 * std::abs(expected));
  EXPECT_NEAR(grad[i].y(), 0.0, 1e-12 * std::abs(expected));
}

// ---------------------------------------------------------------------------
// Velocity divergence (d/n0) sum (u_j - u_i).(r_j - r_i)/r^2 w.

class VelocityDivergence : public ::testing::TestWithParam<KernelType> {};

// u = A r + u0 on a full fluid lattice: (d/n0) sum w (A r).r/r^2 =
// (d/n0) (n0/d) trace A = A_xx + A_yy. With A = [[2, 5], [-3, -0.5]] the
// expected divergence is 1.5 1/s (the off-diagonal terms, a rotation and a
// shear, contribute nothing). Tolerance 1e-10 1/s.
TEST_P(VelocityDivergence, LinearFieldOnFullLatticeIsExact) {
  auto L = lattice(15, 15);
  // re_n (used here) differs from re_lap, so n0 must be the right one.
  const auto kc = latticeConstants(GetParam(), kL0, 2.1 * kL0, 3.1 * kL0);
  const auto nb = neighbours(L.p, 3.3 * kL0);
  Eigen::Matrix2d A;
  A << 2.0, 5.0, -3.0, -0.5;
  for (std::size_t i = 0; i < L.p.size(); ++i) L.p.vel[i] = A * L.p.pos[i] + Vec2(0.3, -0.7);
  std::vector<double> div;
  velocityDivergence(L.p, nb, kc, Vec2::Zero(), 0.0, div);
  for (int j = 4; j < 11; ++j)
    for (int i = 4; i < 11; ++i) EXPECT_NEAR(div[L(i, j)], 1.5, 1e-10) << "at (" << i << ", " << j << ")";
}

// The solid shift: a kinematic (non-fluid) neighbour is seen with velocity
// u_j + dt g - dt a_j, as if the predictor had accelerated it like the fluid.
// Still water after the predictor: fluid u* = dt g, walls at rest with
// a_j = 0: the shifted wall velocity is dt g too, so the divergence is 0
// everywhere (tolerance 1e-12 1/s against terms of g dt/l0 ~ 1 1/s). Without
// the shift the fluid above the wall converges onto it: div < 0 in the first
// fluid row. A wall accelerating with a_j = g (free fall with the fluid)
// cancels the shift: the fluid, at rest, then sees it at rest, div = 0.
TEST_P(VelocityDivergence, KinematicNeighboursSeenAfterTheirPredictor) {
  const auto role = [](int, int j) { return j < 2 ? Role::Dummy : j < 3 ? Role::Boundary : Role::Fluid; };
  auto L = lattice(15, 12, role);
  const auto kc = latticeConstants(GetParam(), kL0, 3.1 * kL0, 3.1 * kL0);
  const auto nb = neighbours(L.p, 3.3 * kL0);
  const double dt = 1e-3;
  const Vec2 g(0, -kG);
  for (std::size_t i = 0; i < L.p.size(); ++i) L.p.vel[i] = L.p.role[i] == Role::Fluid ? Vec2(dt * g) : Vec2::Zero();
  std::vector<double> div;
  velocityDivergence(L.p, nb, kc, dt * g, dt, div);
  for (int j = 2; j < 9; ++j)
    for (int i = 4; i < 11; ++i) EXPECT_NEAR(div[L(i, j)], 0.0, 1e-12) << "at (" << i << ", " << j << ")";
  EXPECT_EQ(div[L(7, 0)], 0.0);  // dummies carry no pressure: not evaluated
  velocityDivergence(L.p, nb, kc, Vec2::Zero(), 0.0, div);
  EXPECT_LT(div[L(7, 3)], -0.1 * kG * dt / kL0);
  // Walls (and dummies) in free fall, fluid at rest: a_j = g cancels dt g.
  for (std::size_t i = 0; i < L.p.size(); ++i) {
    L.p.vel[i] = Vec2::Zero();
    if (L.p.role[i] != Role::Fluid) L.p.acc[i] = g;
  }
  velocityDivergence(L.p, nb, kc, dt * g, dt, div);
  for (int i = 4; i < 11; ++i) EXPECT_NEAR(div[L(i, 3)], 0.0, 1e-12) << "column " << i;
}

INSTANTIATE_TEST_SUITE_P(Kernels, VelocityDivergence, ::testing::Values(KernelType::Linear, KernelType::Koshizuka));

// ---------------------------------------------------------------------------
// Collisions (Koshizuka, Nobe & Oka 1998): for a pair closer than alpha l0
// and approaching (v_rel.e > 0, e = (r_j - r_i)/|r_j - r_i|), the normal
// relative velocity is reversed with restitution e_r; the impulse is shared
// by mass (equal volumes: by density), so momentum is conserved. Tangential
// velocity is untouched. Positions move by dt times the velocity change.

using mps2d::testing::Pair;

Pair pair(const Vec2& xi, const Vec2& vi, double rho_i, const Vec2& xj, const Vec2& vj, double rho_j,
          Role role_j = Role::Fluid) {
  return mps2d::testing::pair(xi, vi, rho_i, xj, vj, rho_j, role_j, 3.3 * kL0);
}

CollisionSettings collisionSettings() {
  CollisionSettings s;
  s.enabled = true;
  s.distance = 0.8;
  s.restitution = 0.2;
  return s;
}

// Head-on, equal densities, 0.5 l0 apart (< 0.8 l0), v_i = (1, 0) and
// v_j = (-1, 0) m/s: v_rel.e = 2 m/s, each gets (1 + e_r) (1/2) 2 = 1.2 m/s
// against the approach: v_i' = -0.2, v_j' = +0.2 m/s. Both sides see the
// pair: 2 hits. Positions move by dt dv. Tolerance 1e-14 m/s.
TEST(Collision, HeadOnEqualMassesExactOutcome) {
  auto q = pair(Vec2(0, 0), Vec2(1, 0), kRho, Vec2(0.5 * kL0, 0), Vec2(-1, 0), kRho);
  const double dt = 1e-3;
  EXPECT_EQ(collide(q.p, q.nb, collisionSettings(), kL0, dt), 2u);
  EXPECT_NEAR(q.p.vel[0].x(), -0.2, 1e-14);
  EXPECT_NEAR(q.p.vel[1].x(), 0.2, 1e-14);
  EXPECT_EQ(q.p.vel[0].y(), 0.0);
  EXPECT_NEAR(q.p.pos[0].x(), -dt * 1.2, 1e-16);
  EXPECT_NEAR(q.p.pos[1].x(), 0.5 * kL0 + dt * 1.2, 1e-16);
}

// Unequal densities (a passive solid of 500 against water), oblique: i at 0
// with v_i = (1, 0.3), j (density 500) at 0.6 l0 (cos 30, sin 30) with
// v_j = (-1, 0.3) + ... Expected from momentum and restitution:
//   m_i dv_i + m_j dv_j = 0,  (v_i' - v_j').e = -e_r (v_i - v_j).e,  tangential parts unchanged.
// Checked directly as those three relations plus the magnitude
// dv_i = -(1 + e_r) m_j/(m_i + m_j) vn e. Tolerance 1e-13 m/s.
TEST(Collision, UnequalMassesObliqueConserveMomentumAndRestitution) {
  const double c = std::sqrt(3.0) / 2, s = 0.5;  // 30 deg
  const Vec2 e(c, s), t(-s, c);
  const Vec2 vi(1.0, 0.3), vj(-1.0, 0.3);
  auto q = pair(Vec2(0, 0), vi, 1000.0, 0.6 * kL0 * e, vj, 500.0);
  const auto set = collisionSettings();
  EXPECT_EQ(collide(q.p, q.nb, set, kL0, 1e-3), 2u);
  const Vec2 dvi = q.p.vel[0] - vi, dvj = q.p.vel[1] - vj;
  const double vn = (vi - vj).dot(e);
  ASSERT_GT(vn, 0.0);
  EXPECT_NEAR((1000.0 * dvi + 500.0 * dvj).norm(), 0.0, 1e-10);                // momentum (kg/m^3 m/s)
  EXPECT_NEAR((q.p.vel[0] - q.p.vel[1]).dot(e), -set.restitution * vn, 1e-13);  // restitution
  EXPECT_NEAR(dvi.dot(t), 0.0, 1e-14);                                          // tangential untouched
  EXPECT_NEAR(dvj.dot(t), 0.0, 1e-14);
  EXPECT_NEAR(dvi.dot(e), -(1.0 + set.restitution) * 500.0 / 1500.0 * vn, 1e-13);
}

// A wall partner has infinite mass: the fluid particle's normal velocity is
// reversed with restitution, the wall is untouched. Fluid at (0, 0.5 l0)
// above a wall particle at the origin, falling at v = (0.4, -2): v' =
// (0.4, +0.4). A dummy partner is ignored (dummies are behind the wall).
TEST(Collision, WallPartnerIsImmovableDummyIgnored) {
  auto q = pair(Vec2(0, 0.5 * kL0), Vec2(0.4, -2.0), kRho, Vec2(0, 0), Vec2::Zero(), kRho, Role::Boundary);
  EXPECT_EQ(collide(q.p, q.nb, collisionSettings(), kL0, 1e-3), 1u);
  EXPECT_NEAR(q.p.vel[1].x(), 0.4, 1e-14);
  EXPECT_NEAR(q.p.vel[1].y(), 0.4, 1e-14);
  EXPECT_EQ(q.p.vel[0], Vec2::Zero());
  auto d = pair(Vec2(0, 0.5 * kL0), Vec2(0.4, -2.0), kRho, Vec2(0, 0), Vec2::Zero(), kRho, Role::Dummy);
  EXPECT_EQ(collide(d.p, d.nb, collisionSettings(), kL0, 1e-3), 0u);
  EXPECT_EQ(d.p.vel[1], Vec2(0.4, -2.0));
}

// Untouched: a receding pair at 0.5 l0; an approaching pair at 0.81 l0
// (just beyond alpha l0 = 0.8 l0); and an approaching pair at 0.79 l0 is hit
// (the distance is alpha l0, not alpha alone or l0).
TEST(Collision, RecedingOrDistantPairsUntouched) {
  const auto set = collisionSettings();
  auto rec = pair(Vec2(0, 0), Vec2(-1, 0), kRho, Vec2(0.5 * kL0, 0), Vec2(1, 0), kRho);
  EXPECT_EQ(collide(rec.p, rec.nb, set, kL0, 1e-3), 0u);
  EXPECT_EQ(rec.p.vel[0], Vec2(-1, 0));
  EXPECT_EQ(rec.p.vel[1], Vec2(1, 0));
  EXPECT_EQ(rec.p.pos[0], Vec2(0, 0));
  auto far = pair(Vec2(0, 0), Vec2(1, 0), kRho, Vec2(0.81 * kL0, 0), Vec2(-1, 0), kRho);
  EXPECT_EQ(collide(far.p, far.nb, set, kL0, 1e-3), 0u);
  EXPECT_EQ(far.p.vel[0], Vec2(1, 0));
  auto near = pair(Vec2(0, 0), Vec2(1, 0), kRho, Vec2(0.79 * kL0, 0), Vec2(-1, 0), kRho);
  EXPECT_EQ(collide(near.p, near.nb, set, kL0, 1e-3), 2u);
  EXPECT_NEAR(near.p.vel[0].x(), -0.2, 1e-14);
}

// Overlap (CollisionSettings::overlap): two surface particles lying 1e-3 l0
// apart with the same velocity (nothing approaches, so the velocity rule is
// blind to them) are moved apart along their line of centres to 0.5 l0,
// shared by mass: the centre of mass stays (1000 and 500 kg/m^3: the water
// particle moves a third of the gap), velocities are untouched. Exactly
// coincident particles part along x, the lower id to the left. A wall
// partner does not move; overlap = 0 turns the rule off.
TEST(Collision, OverlappingPairsArePartedToTheOverlapDistance) {
  const auto set = collisionSettings();
  ASSERT_EQ(set.overlap, 0.5);
  const Vec2 v(0.3, -0.1), dir = Vec2(3, 4) / 5.0;
  auto q = pair(Vec2(0, 0), v, 1000.0, 1e-3 * kL0 * dir, v, 500.0);
  const Vec2 com = (1000.0 * q.p.pos[0] + 500.0 * q.p.pos[1]) / 1500.0;
  EXPECT_EQ(collide(q.p, q.nb, set, kL0, 1e-3), 0u);  // not a collision: nothing approaches
  EXPECT_NEAR((q.p.pos[1] - q.p.pos[0]).norm(), 0.5 * kL0, 1e-15);
  EXPECT_NEAR(((q.p.pos[1] - q.p.pos[0]).normalized() - dir).norm(), 0.0, 1e-12);
  EXPECT_NEAR(((1000.0 * q.p.pos[0] + 500.0 * q.p.pos[1]) / 1500.0 - com).norm(), 0.0, 1e-16);
  EXPECT_EQ(q.p.vel[0], v);
  EXPECT_EQ(q.p.vel[1], v);

  auto same = pair(Vec2(1, 1), v, kRho, Vec2(1, 1), v, kRho);
  collide(same.p, same.nb, set, kL0, 1e-3);
  const bool first_lower = same.p.id[0] < same.p.id[1];
  EXPECT_NEAR(same.p.pos[first_lower ? 1 : 0].x() - same.p.pos[first_lower ? 0 : 1].x(), 0.5 * kL0, 1e-15);
  EXPECT_EQ(same.p.pos[0].y(), 1.0);

  auto wall = pair(Vec2(0, 0.1 * kL0), Vec2::Zero(), kRho, Vec2(0, 0), Vec2::Zero(), kRho, Role::Boundary);
  collide(wall.p, wall.nb, set, kL0, 1e-3);
  EXPECT_NEAR(wall.p.pos[1].y(), 0.5 * kL0, 1e-15);
  EXPECT_EQ(wall.p.pos[0], Vec2(0, 0));

  auto off_set = set;
  off_set.overlap = 0.0;
  auto off = pair(Vec2(0, 0), v, kRho, Vec2(1e-3 * kL0, 0), v, kRho);
  collide(off.p, off.nb, off_set, kL0, 1e-3);
  EXPECT_EQ(off.p.pos[1], Vec2(1e-3 * kL0, 0));
}

// ---------------------------------------------------------------------------
// Free surface (eq 13): n_i < beta n0 on particles that carry pressure.

struct BlockFlags {
  int wrong = 0, flagged = 0;
};

// A 12 x 12 block of fluid in the open, beta = 0.97: which layers fall
// below 0.97 n0 is a property of the stencil (n/n0 of the particle k layers
// in from a straight edge, hand-summed over the missing rows):
//   re = 2.1 l0: layer 0 at 0.66 (linear) / 0.68 (Koshizuka), layer 1 at
//                0.987 / 0.992, and 0.973 / 0.985 at a second-layer corner;
//   re = 3.1 l0: layer 0 at 0.62 / 0.64, layer 1 at 0.876 / 0.918,
//                layer 2 at 0.996 / 0.998.
// So exactly one outer layer is flagged with re = 2.1 l0 and exactly two with
// re = 3.1 l0 (the README's "top two rows"), and no interior particle.
BlockFlags blockFlags(KernelType k, double re, int layers, double count_ratio) {
  auto L = lattice(12, 12);
  const auto kc = latticeConstants(k, kL0, re * kL0, 3.1 * kL0);
  const auto nb = neighbours(L.p, 3.3 * kL0);
  numberDensity(L.p, nb, kc, L.p.number_density);
  markFreeSurface(L.p, nb, kc, 0.97, count_ratio);
  BlockFlags f;
  for (int j = 0; j < 12; ++j)
    for (int i = 0; i < 12; ++i) {
      const int layer = std::min(std::min(i, j), std::min(11 - i, 11 - j));
      const bool flag = L.p.free_surface[L(i, j)] != 0;
      f.flagged += flag;
      f.wrong += flag != (layer < layers);
    }
  return f;
}

class FreeSurface : public ::testing::TestWithParam<KernelType> {};

TEST_P(FreeSurface, BlockFlagsExactlyTheOuterLayers) {
  const auto one = blockFlags(GetParam(), 2.1, 1, 0.0);
  EXPECT_EQ(one.wrong, 0);
  EXPECT_EQ(one.flagged, 44);  // 12^2 - 10^2
  const auto two = blockFlags(GetParam(), 3.1, 2, 0.0);
  EXPECT_EQ(two.wrong, 0);
  EXPECT_EQ(two.flagged, 80);  // 12^2 - 8^2
}

INSTANTIATE_TEST_SUITE_P(Kernels, FreeSurface, ::testing::Values(KernelType::Linear, KernelType::Koshizuka));

// The auxiliary neighbour-count criterion (Lee et al. 2011): a particle
// below beta n0 stays flagged only with fewer than ratio N0 neighbours
// within re_n. re_n = 2.1 l0: N0 = 12 (4 at l0, 4 at sqrt2 l0, 4 at 2 l0).
// On the 12 x 12 block an edge particle has 8 neighbours, a corner 5, the
// edge particle next to a corner 7. With ratio 0.7 (limit 8.4) the whole
// outer layer stays flagged; with ratio 0.6 (limit 7.2) only the 4 corners
// and the 8 particles next to them.
TEST(FreeSurfaceCount, NeighbourCountCriterionOnABlock) {
  const auto kc = latticeConstants(KernelType::Linear, kL0, 2.1 * kL0, 3.1 * kL0);
  ASSERT_EQ(kc.count0, 12.0);
  EXPECT_EQ(blockFlags(KernelType::Linear, 2.1, 1, 0.7).wrong, 0);
  auto L = lattice(12, 12);
  const auto nb = neighbours(L.p, 3.3 * kL0);
  numberDensity(L.p, nb, kc, L.p.number_density);
  markFreeSurface(L.p, nb, kc, 0.97, 0.6);
  int flagged = 0, wrong = 0;
  for (int j = 0; j < 12; ++j)
    for (int i = 0; i < 12; ++i) {
      const int ei = std::min(i, 11 - i), ej = std::min(j, 11 - j);
      const bool expect = (ei == 0 && ej <= 1) || (ej == 0 && ei <= 1);
      const bool flag = L.p.free_surface[L(i, j)] != 0;
      flagged += flag;
      wrong += flag != expect;
    }
  EXPECT_EQ(wrong, 0);
  EXPECT_EQ(flagged, 12);
}

// The criterion's purpose: an interior particle whose number density dips
// (set here by hand to 0.9 n0) has the full N0 neighbours, so it is a false
// surface particle under eq 13 alone and not with the count criterion. Dummies
// never carry pressure, so they are never flagged; walls are.
TEST(FreeSurfaceCount, InteriorDipAndRoles) {
  const auto role = [](int i, int) { return i == 0 ? Role::Dummy : i == 1 ? Role::Boundary : Role::Fluid; };
  auto L = lattice(12, 12, role);
  const auto kc = latticeConstants(KernelType::Linear, kL0, 2.1 * kL0, 3.1 * kL0);
  const auto nb = neighbours(L.p, 3.3 * kL0);
  numberDensity(L.p, nb, kc, L.p.number_density);
  L.p.number_density[L(6, 6)] = 0.9 * kc.n0;
  markFreeSurface(L.p, nb, kc, 0.97, 0.0);
  EXPECT_EQ(L.p.free_surface[L(6, 6)], 1);
  EXPECT_EQ(L.p.free_surface[L(0, 6)], 0);  // dummy, n far below beta n0
  EXPECT_EQ(L.p.free_surface[L(1, 6)], 0);  // wall one layer in (dummies beside it): 0.987 n0
  EXPECT_EQ(L.p.free_surface[L(1, 0)], 1);  // wall at the block's bottom edge
  markFreeSurface(L.p, nb, kc, 0.97, 0.8);
  EXPECT_EQ(L.p.free_surface[L(6, 6)], 0);
}

// The neighbour-centroid test (Khayyer, Gotoh & Shao 2009): with re = 3.1
// l0 (linear kernel) the centroid offset |sum (r_j - r_i) w| / n0 of a
// straight edge's particles is 0.51 l0 on the outer layer, 0.25 l0 one
// layer in and 0.01 l0 two layers in (printed below; larger at corners,
// where two edges add). With asymmetry 0.2 l0 both flagged layers stay
// flagged as with eq 13 alone (80 particles); with 0.4 l0 only the outer
// one (44). An interior particle whose n dips to 0.9 n0 has a
// balanced neighbourhood (offset 0 on the lattice): eq 13 alone flags it,
// the centroid test does not.
TEST(FreeSurfaceAsymmetry, CentroidCriterionOnABlock) {
  auto L = lattice(12, 12);
  const auto kc = latticeConstants(KernelType::Linear, kL0, 3.1 * kL0, 3.1 * kL0);
  const auto nb = neighbours(L.p, 3.3 * kL0);
  numberDensity(L.p, nb, kc, L.p.number_density);
  auto offsetOf = [&](std::size_t i) {
    Vec2 o = Vec2::Zero();
    for (std::size_t k = nb.begin(i); k < nb.end(i); ++k)
      o += (L.p.pos[nb.index[k]] - L.p.pos[i]) * weight(kc.type, nb.dist[k], kc.re_n);
    return o.norm() / kc.n0 / kL0;
  };
  std::printf("  centroid offset: layer 0 %.3f l0, layer 1 %.3f l0, layer 2 %.3f l0\n", offsetOf(L(6, 0)),
              offsetOf(L(6, 1)), offsetOf(L(6, 2)));
  EXPECT_NEAR(offsetOf(L(6, 6)), 0.0, 1e-12);
  auto count = [&](double asym) {
    markFreeSurface(L.p, nb, kc, 0.97, 0.0, asym);
    int n = 0;
    for (std::size_t i = 0; i < L.p.size(); ++i) n += L.p.free_surface[i];
    return n;
  };
  EXPECT_EQ(count(0.0), 80);
  EXPECT_EQ(count(0.2), 80);
  EXPECT_EQ(count(0.4), 44);
  L.p.number_density[L(6, 6)] = 0.9 * kc.n0;
  markFreeSurface(L.p, nb, kc, 0.97, 0.0, 0.0);
  EXPECT_EQ(L.p.free_surface[L(6, 6)], 1);
  markFreeSurface(L.p, nb, kc, 0.97, 0.0, 0.2);
  EXPECT_EQ(L.p.free_surface[L(6, 6)], 0);
  EXPECT_EQ(L.p.free_surface[L(6, 0)], 1);
}

// Every connected piece of pressure-carrying water keeps a Dirichlet
// particle (else its block of eq 9 is singular). Two 5 x 5 blocks of fluid
// 5 l0 apart (four columns of dummies between them, beyond re_lap = 3.1
// l0) with every flag cleared get one flag each, at the block's particle
// of least n (a corner); a block that already has a flag gets none; and
// the same blocks 3 l0 apart (within re_lap) are one piece and get one.
TEST(FreeSurfaceAsymmetry, EveryPieceOfWaterKeepsADirichletParticle) {
  const auto role = [](int i, int) { return i >= 5 && i <= 8 ? Role::Dummy : Role::Fluid; };
  auto L = lattice(14, 5, role);
  const auto kc = latticeConstants(KernelType::Linear, kL0, 3.1 * kL0, 3.1 * kL0);
  const auto nb = neighbours(L.p, 3.3 * kL0);
  numberDensity(L.p, nb, kc, L.p.number_density);
  auto flagged = [&](int i0, int i1) {
    std::vector<std::size_t> f;
    for (int j = 0; j < 5; ++j)
      for (int i = i0; i <= i1; ++i)
        if (L.p.free_surface[L(i, j)]) f.push_back(L(i, j));
    return f;
  };
  auto leastN = [&](int i0, int i1) {
    double m = 1e300;
    for (int j = 0; j < 5; ++j)
      for (int i = i0; i <= i1; ++i) m = std::min(m, L.p.number_density[L(i, j)]);
    return m;
  };
  std::fill(L.p.free_surface.begin(), L.p.free_surface.end(), 0);
  anchorClusters(L.p, nb, kc.re_lap);
  const auto left = flagged(0, 4), right = flagged(9, 13);
  ASSERT_EQ(left.size(), 1u);
  ASSERT_EQ(right.size(), 1u);
  EXPECT_EQ(L.p.number_density[left[0]], leastN(0, 4));
  EXPECT_EQ(L.p.number_density[right[0]], leastN(9, 13));
  EXPECT_EQ(flagged(5, 8).size(), 0u);  // dummies carry no pressure
  std::fill(L.p.free_surface.begin(), L.p.free_surface.end(), 0);
  L.p.free_surface[L(2, 2)] = 1;
  anchorClusters(L.p, nb, kc.re_lap);
  EXPECT_EQ(flagged(0, 4).size(), 1u);
  EXPECT_EQ(L.p.free_surface[L(2, 2)], 1);
  EXPECT_EQ(flagged(9, 13).size(), 1u);
  // The same blocks 3 l0 apart (two dummy columns) are one piece: one flag.
  const auto role2 = [](int i, int) { return i >= 5 && i <= 6 ? Role::Dummy : Role::Fluid; };
  auto M = lattice(12, 5, role2);
  const auto nb2 = neighbours(M.p, 3.3 * kL0);
  numberDensity(M.p, nb2, kc, M.p.number_density);
  anchorClusters(M.p, nb2, kc.re_lap);
  int n = 0;
  for (std::size_t i = 0; i < M.p.size(); ++i) n += M.p.free_surface[i];
  EXPECT_EQ(n, 1);
}

// ---------------------------------------------------------------------------
// Viscous Laplacian (eq 6 on the velocity, radius re_lap, over neighbours that
// carry pressure), on fluid particles only.

class ViscousLaplacian : public ::testing::TestWithParam<KernelType> {};

// u = (x^2 + 4 x - y, 3 y^2 - x y + 2), x, y from the centre particle: in
// sum w (u_j - u_i) the odd terms and x y cancel and sum w dx^2 =
// sum w dy^2 = lambda n0_lap/2, so eq 6 gives (2d/(lambda n0_lap))
// (lambda n0_lap/2) = d = 2 per unit coefficient of x^2 or y^2: lap u = (2, 6)
// exactly, at every particle with a full stencil. A linear field gives 0.
// Tolerance: 1e-8 (each term is ~ dx^2 w/lambda ~ 1).
TEST_P(ViscousLaplacian, QuadraticFieldOnFullLatticeIsExact) {
  auto L = lattice(17, 17);
  const auto kc = latticeConstants(GetParam(), kL0, 2.1 * kL0, 3.1 * kL0);
  const auto nb = neighbours(L.p, 3.3 * kL0);
  const Vec2 c = L.pos(8, 8);
  for (std::size_t i = 0; i < L.p.size(); ++i) {
    const Vec2 r = L.p.pos[i] - c;
    const double x = r.x(), y = r.y();
    L.p.vel[i] = Vec2(x * x + 4 * x - y, 3 * y * y - x * y + 2);
  }
  std::vector<Vec2> lap;
  velocityLaplacian(L.p, nb, kc, lap);
  for (int j = 4; j < 13; ++j)
    for (int i = 4; i < 13; ++i) {
      EXPECT_NEAR(lap[L(i, j)].x(), 2.0, 1e-8) << "at (" << i << ", " << j << ")";
      EXPECT_NEAR(lap[L(i, j)].y(), 6.0, 1e-8) << "at (" << i << ", " << j << ")";
    }
  for (std::size_t i = 0; i < L.p.size(); ++i) L.p.vel[i] = Vec2(2 * L.p.pos[i].x() - L.p.pos[i].y() + 1, 5 * L.p.pos[i].y());
  velocityLaplacian(L.p, nb, kc, lap);
  for (int j = 4; j < 13; ++j)
    for (int i = 4; i < 13; ++i) EXPECT_NEAR(lap[L(i, j)].norm(), 0.0, 1e-9) << "at (" << i << ", " << j << ")";
}

// Walls carry pressure and enter (the no-slip drag of a wall at rest);
// dummies do not: with the lattice's bottom two rows dummies, changing their
// velocity changes nothing, while changing a wall row's velocity does. Wall
// and dummy particles themselves get 0 (only fluid is viscous).
TEST_P(ViscousLaplacian, WallsEnterDummiesDoNot) {
  const auto role = [](int, int j) { return j < 2 ? Role::Dummy : j < 3 ? Role::Boundary : Role::Fluid; };
  auto L = lattice(15, 12, role);
  const auto kc = latticeConstants(GetParam(), kL0, 2.1 * kL0, 3.1 * kL0);
  const auto nb = neighbours(L.p, 3.3 * kL0);
  for (std::size_t i = 0; i < L.p.size(); ++i) L.p.vel[i] = L.p.role[i] == Role::Fluid ? Vec2(0.1, 0) : Vec2::Zero();
  std::vector<Vec2> a, b;
  velocityLaplacian(L.p, nb, kc, a);
  for (std::size_t i = 0; i < L.p.size(); ++i)
    if (L.p.role[i] == Role::Dummy) L.p.vel[i] = Vec2(1e6, -1e6);
  velocityLaplacian(L.p, nb, kc, b);
  EXPECT_EQ(a[L(7, 3)], b[L(7, 3)]);
  EXPECT_LT(a[L(7, 3)].x(), 0.0);  // the wall at rest drags the fluid above it
  EXPECT_EQ(a[L(7, 2)], Vec2::Zero());
  EXPECT_EQ(b[L(7, 0)], Vec2::Zero());
  // The fluid far from the wall, in uniform motion, has none.
  EXPECT_NEAR(a[L(7, 9)].norm(), 0.0, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Kernels, ViscousLaplacian, ::testing::Values(KernelType::Linear, KernelType::Koshizuka));

// ---------------------------------------------------------------------------
// The reference lattice of n0 and lambda (eqs 5, 7; core/kernel.hpp).

// Against the shells written out by hand, one particle per l0^2 on both,
// linear kernel, re_n = re_lap = 3.1 l0:
// - square: 4 at l0, 4 at sqrt 2, 4 at 2, 8 at sqrt 5, 4 at sqrt 8 and 4 at 3
//   (28 within re);
// - hexagonal of spacing a = l0 sqrt(2/sqrt 3) = 1.0746 l0: 6 at a, 6 at
//   sqrt 3 a, 6 at 2a and 12 at sqrt 7 a (30; the next shell, 3a = 3.22 l0,
//   is outside).
// The ratio of the two n0, 1.0155, is the figure docs/pressure/measurements.md ("The
// water's volume, and the lattice n0 is taken on") gives for the settled water's excess. Tolerance 1e-12 relative.
TEST(ReferenceLattice, ConstantsAreTheShellSumsOfEachLattice) {
  struct Shell {
    double r;  // in l0
    int count;
  };
  const double re = 3.1, a = std::sqrt(2.0 / std::sqrt(3.0));
  const std::vector<Shell> square = {{1, 4}, {std::sqrt(2.0), 4}, {2, 4}, {std::sqrt(5.0), 8}, {std::sqrt(8.0), 4}, {3, 4}};
  const std::vector<Shell> hexagonal = {{a, 6}, {std::sqrt(3.0) * a, 6}, {2 * a, 6}, {std::sqrt(7.0) * a, 12}};
  const auto check = [&](ReferenceLattice lat, const std::vector<Shell>& shells) {
    double n0 = 0, wr2 = 0, count = 0;
    for (const Shell& s : shells) {
      const double w = 1.0 - s.r / re;
      n0 += s.count * w;
      wr2 += s.count * w * s.r * s.r * kL0 * kL0;
      count += s.count;
    }
    const auto kc = latticeConstants(KernelType::Linear, kL0, re * kL0, re * kL0, lat);
    EXPECT_NEAR(kc.n0, n0, 1e-12 * n0) << referenceLatticeName(lat);
    EXPECT_NEAR(kc.n0_lap, n0, 1e-12 * n0) << referenceLatticeName(lat);
    EXPECT_NEAR(kc.lambda, wr2 / n0, 1e-12 * wr2 / n0) << referenceLatticeName(lat);
    EXPECT_EQ(kc.count0, count) << referenceLatticeName(lat);
    return kc.n0;
  };
  const double n_square = check(ReferenceLattice::Square, square);
  const double n_hex = check(ReferenceLattice::Hexagonal, hexagonal);
  EXPECT_NEAR(n_hex / n_square, 1.0155, 5e-5);
  // The default is the seed's square lattice.
  EXPECT_EQ(latticeConstants(KernelType::Linear, kL0, re * kL0, re * kL0).n0, n_square);
}

// The core's own eq 5 on a hexagonal cloud of one particle per l0^2 gives the
// hexagonal n0 at every particle at least re from the cloud's edge, for both
// kernels: the constants and the operator describe the same packing.
// Tolerance 1e-12 relative (a sum of 30 terms).
TEST(ReferenceLattice, HexagonalCloudHasTheHexagonalNumberDensity) {
  const double a = kL0 * std::sqrt(2.0 / std::sqrt(3.0));
  for (const KernelType type : {KernelType::Linear, KernelType::Koshizuka}) {
    Particles p;
    const int n = 17;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        p.add(Kind::Fluid, Role::Fluid, Vec2((i + 0.5 * (j % 2)) * a, j * 0.5 * std::sqrt(3.0) * a), Vec2::Zero(), kRho, -1);
    const auto kc = latticeConstants(type, kL0, 3.1 * kL0, 3.1 * kL0, ReferenceLattice::Hexagonal);
    const auto nb = neighbours(p, 3.3 * kL0);
    std::vector<double> nd;
    numberDensity(p, nb, kc, nd);
    const Vec2 centre = p.pos[static_cast<std::size_t>((n / 2) * n + n / 2)];
    int checked = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec2 d = p.pos[i] - centre;
      if (std::abs(d.x()) > 4 * a || std::abs(d.y()) > 4 * a) continue;
      EXPECT_NEAR(nd[i], kc.n0, 1e-12 * kc.n0) << kernelName(type) << " particle " << i;
      ++checked;
    }
    EXPECT_GT(checked, 40);
    EXPECT_GT(kc.n0, latticeConstants(type, kL0, 3.1 * kL0, 3.1 * kL0).n0);
  }
}

TEST(ReferenceLattice, NamesRoundTripAndUnknownNamesAreRefused) {
  for (const auto& name : referenceLatticeNames())
    EXPECT_EQ(referenceLatticeName(referenceLatticeFromName(name)), name);
  EXPECT_THROW(referenceLatticeFromName("hex"), std::invalid_argument);
}

}  // namespace
