// The pressure Poisson equation (core/pressure.{hpp,cpp}, eq 9 with the
// Laplacian of eq 6) on the still-water scene (data/still_water.ini: 70 x 30
// fluid particles, l0 = 0.01 m, depth h = 0.3 m, dt = 1e-3 s).
//
// References:
//  - structure of A (pressure.hpp): A_ij = -c w_ij 2/(rho_i+rho_j) for
//    unknown neighbours, A_ii = sum over all pressure-carrying neighbours and
//    dry dummies + alpha/dt^2: symmetric, positive diagonal, weakly diagonally
//    dominant, and positive definite when every cluster touches the surface;
//  - the CG stopping rule |b - A P| <= cg_tolerance |b| (Eigen's CG);
//  - hydrostatics P = rho g (h - y) for water at rest (still_water.ini).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "app/scene.hpp"
#include "tests/test_support.hpp"

using namespace mps2d;

namespace {

std::string dataPath(const std::string& f) { return std::string(MPS2D_SOURCE_DIR) + "/data/" + f; }

BuiltScene stillWater(const std::vector<std::string>& overrides = {}) {
  return buildScene(readScene(dataPath("still_water.ini"), overrides));
}

// A small tank (0.1 m x 0.1 m, water 0.1 m x 0.06 m: 60 fluid particles) for
// the dense eigenvalue check.
BuiltScene smallTank() {
  const std::string text =
      "[domain]\nl0 = 0.01\n[time]\nend_time = 1\ndt = 1e-3\n"
      "[tank.main]\nwidth = 0.1\nheight = 0.1\n[water.body]\nx = 0\ny = 0\nwidth = 0.1\nheight = 0.06\n";
  return buildScene(parseScene(text, "small_tank.ini"));
}

struct RowFigures {
  double min_diag = 1e300;
  double worst_dominance = 1e300;  // min over rows of (A_ii - sum_j |A_ij|) / A_ii
};

RowFigures rowFigures(const SparseMatrixR& A) {
  RowFigures f;
  for (Eigen::Index r = 0; r < A.outerSize(); ++r) {
    double diag = 0.0, off = 0.0;
    for (SparseMatrixR::InnerIterator it(A, r); it; ++it) {
      if (it.col() == r) diag += it.value();
      else off += std::abs(it.value());
    }
    f.min_diag = std::min(f.min_diag, diag);
    f.worst_dominance = std::min(f.worst_dominance, (diag - off) / diag);
  }
  return f;
}

double maxAbs(const SparseMatrixR& A) {
  double m = 0.0;
  for (Eigen::Index k = 0; k < A.nonZeros(); ++k) m = std::max(m, std::abs(A.valuePtr()[k]));
  return m;
}

}  // namespace

// Symmetry: A_ij and A_ji use the same weight of the same distance and the
// same density mean, so they are equal to rounding; tolerance 1e-14 relative
// to max |A| (measured: 0, i.e. bit-equal).
TEST(PressureEquation, MatrixIsSymmetric) {
  auto b = stillWater();
  b.sim->step();
  const SparseMatrixR& A = b.sim->pressureSolver().matrix();
  ASSERT_GT(A.rows(), 2000);
  ASSERT_EQ(A.rows(), A.cols());
  SparseMatrixR At = A.transpose();
  SparseMatrixR D = A - At;
  const double asym = D.nonZeros() ? maxAbs(D) : 0.0;
  std::printf("  unknowns %ld, nonzeros %ld, max|A - A^T| / max|A| = %.3g\n", long(A.rows()), long(A.nonZeros()),
              asym / maxAbs(A));
  EXPECT_LT(asym / maxAbs(A), 1e-14);
}

// Every row: A_ii > 0 and A_ii >= sum_{j != i} |A_ij| (weak dominance; the
// free-surface neighbours and dry dummies add to A_ii only). Tolerance: 1e-12
// relative on the dominance margin (sums of ~30 terms of one sign).
TEST(PressureEquation, PositiveDiagonalAndWeakDiagonalDominance) {
  auto b = stillWater();
  b.sim->step();
  const auto f = rowFigures(b.sim->pressureSolver().matrix());
  std::printf("  min A_ii = %.6g, min (A_ii - sum|A_ij|)/A_ii = %.3g\n", f.min_diag, f.worst_dominance);
  EXPECT_GT(f.min_diag, 0.0);
  EXPECT_GE(f.worst_dominance, -1e-12);
}

// Positive definite: the sparse Cholesky factorisation of the full
// still-water matrix succeeds, and the smallest eigenvalue of a small tank's
// matrix (dense, 60 unknowns) is positive (reference: > 0; measured value
// printed, relative to the largest).
TEST(PressureEquation, MatrixIsPositiveDefinite) {
  {
    auto b = stillWater();
    b.sim->step();
    const Eigen::SparseMatrix<double> A = b.sim->pressureSolver().matrix();
    Eigen::SimplicialLLT<Eigen::SparseMatrix<double>> llt(A);
    EXPECT_EQ(llt.info(), Eigen::Success);
  }
  auto b = smallTank();
  b.sim->step();
  const Eigen::MatrixXd A = Eigen::MatrixXd(b.sim->pressureSolver().matrix());
  ASSERT_GT(A.rows(), 50);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(A, Eigen::EigenvaluesOnly);
  ASSERT_EQ(es.info(), Eigen::Success);
  const double lmin = es.eigenvalues().minCoeff(), lmax = es.eigenvalues().maxCoeff();
  std::printf("  small tank: %ld unknowns, lambda_min = %.6g, lambda_max = %.6g (ratio %.3g)\n", long(A.rows()), lmin,
              lmax, lmin / lmax);
  EXPECT_GT(lmin, 0.0);
  EXPECT_GT(lmin / lmax, 1e-8);  // far from singular, not just positive by rounding
}

// The solved pressure satisfies A P = b: true relative residual
// |b - A P| / |b| <= 2 cg_tolerance (factor 2 for the drift of CG's
// recursively updated residual from the true one). Negative pressures are not
// clipped here (solver.clip_negative_pressure = false) so p.pressure is the
// CG solution itself.
TEST(PressureEquation, SolutionSatisfiesTheSystem) {
  auto b = stillWater({"solver.clip_negative_pressure=false"});
  const auto r = b.sim->step();
  EXPECT_TRUE(r.pressure.converged);
  const auto& ps = b.sim->pressureSolver();
  const auto& rows = ps.unknownParticles();
  const auto& p = b.sim->particles();
  Eigen::VectorXd P(static_cast<Eigen::Index>(rows.size()));
  for (std::size_t k = 0; k < rows.size(); ++k) P[static_cast<Eigen::Index>(k)] = p.pressure[rows[k]];
  const double tol = b.sim->settings().pressure.cg_tolerance;
  const double rel = (ps.rhs() - ps.matrix() * P).norm() / ps.rhs().norm();
  std::printf("  %d CG iterations, reported residual %.3g, true residual %.3g (tolerance %.3g)\n",
              r.pressure.iterations, r.pressure.residual, rel, tol);
  EXPECT_LE(r.pressure.residual, tol);
  EXPECT_LE(rel, 2.0 * tol);
  EXPECT_EQ(r.pressure.unknowns, rows.size());
  // Free-surface particles and dummies carry P = 0.
  // (Exact zero: solve() assigns 0.0 to them.)
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.free_surface[i] || p.role[i] == Role::Dummy) {
      EXPECT_EQ(p.pressure[i], 0.0) << "particle " << i;
    }
  }
}

// The velocity sources of the pressure equation (pressure.hpp) on the still
// water after one step, with the fluid's velocity replaced by a uniform
// convergence u = -a (x - x_c) toward the middle of the water, walls at rest
// and no dummy term: at an interior particle every velocity source must ask
// for pressure (b > 0, the flow compresses), and higher_order's b must be
// exactly (Dn/Dt)/(n0 dt) + gamma (n - n0)/(n0 dt^2) of numberDensityRate,
// the error-compensating one that with (1 + |e|) and |dt Dn/Dt / n0| in
// place of 1 and gamma. Tolerance: round-off.
TEST(PressureEquation, VelocitySourcesAskForPressureWhereTheFlowConverges) {
  auto b = stillWater();
  b.sim->step();
  Particles p = b.sim->particles();
  const auto& kc = b.sim->kernel();
  const auto& nb = b.sim->neighbors();
  const double dt = b.sim->settings().time.dt, a = 0.5;
  const Vec2 xc(0.35, 0.15);
  std::size_t c = p.size();
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.vel[i] = p.role[i] == Role::Fluid ? Vec2(-a * (p.pos[i] - xc)) : Vec2::Zero();
    if (p.role[i] == Role::Fluid && (c == p.size() || (p.pos[i] - xc).norm() < (p.pos[c] - xc).norm())) c = i;
  }
  ASSERT_LT(c, p.size());
  ASSERT_FALSE(p.free_surface[c]);
  std::vector<double> rate;
  numberDensityRate(p, nb, kc, Vec2::Zero(), 0.0, rate);
  EXPECT_GT(rate[c], 0.0);
  const double e = (p.number_density[c] - kc.n0) / kc.n0;
  for (const std::string src : {"tanaka_masunaga", "higher_order", "error_compensating"}) {
    PressureSettings s = b.sim->settings().pressure;
    s.source = sourceTermFromName(src);
    PressureSolver ps;
    ps.assemble(p, nb, kc, s, DummyPressure{false, b.sim->settings().gravity}, dt);
    const auto& rows = ps.unknownParticles();
    const auto at = std::find(rows.begin(), rows.end(), c);
    ASSERT_NE(at, rows.end()) << src;
    const double bc = ps.rhs()[at - rows.begin()];
    EXPECT_GT(bc, 0.0) << src;
    const double hs = rate[c] / (kc.n0 * dt);
    if (src == "higher_order") {
      EXPECT_NEAR(bc, hs + s.gamma * e / (dt * dt), 1e-12 * std::abs(bc));
    } else if (src == "error_compensating") {
      EXPECT_NEAR(bc, (1 + std::abs(e)) * hs + std::abs(dt * rate[c] / kc.n0) * e / (dt * dt), 1e-12 * std::abs(bc));
    }
  }
}

// One CG iteration from a zero initial guess cannot reach 1e-8: solve()
// reports converged = false with iterations = 1.
TEST(PressureEquation, OneIterationDoesNotConverge) {
  auto b = stillWater();
  b.sim->step();
  Particles p = b.sim->particles();
  std::fill(p.pressure.begin(), p.pressure.end(), 0.0);
  PressureSettings s = b.sim->settings().pressure;
  s.cg_max_iterations = 1;
  PressureSolver ps;
  ps.assemble(p, b.sim->neighbors(), b.sim->kernel(), s, DummyPressure{true, b.sim->settings().gravity},
              b.sim->settings().time.dt);
  const auto rep = ps.solve(p, s);
  EXPECT_FALSE(rep.converged);
  EXPECT_EQ(rep.iterations, 1);
  EXPECT_GT(rep.residual, s.cg_tolerance);
  EXPECT_GT(rep.unknowns, 2000u);
}

// ... and Simulation::step turns that into a SimulationError whose message
// names the time, the iterations and the option to change.
TEST(PressureEquation, NonConvergenceStopsTheStepWithAClearMessage) {
  auto b = stillWater({"solver.cg_max_iterations=1"});
  try {
    b.sim->step();
    FAIL() << "expected SimulationError";
  } catch (const SimulationError& e) {
    const std::string m = e.what();
    std::printf("  message: %s\n", m.c_str());
    EXPECT_NE(m.find("t = 0.001 s"), std::string::npos) << m;
    EXPECT_NE(m.find("1 CG iterations"), std::string::npos) << m;
    EXPECT_NE(m.find("solver.cg_max_iterations = 1"), std::string::npos) << m;
    EXPECT_NE(m.find("did not converge"), std::string::npos) << m;
  }
}

namespace {

struct FirstStep {
  double max_rel_p_error = 0.0;     // over fluid deeper than 3 l0: |P - rho g d| / (rho g d)
  double max_abs_p_error = 0.0;     // same, |P - rho g d| [Pa]
  double slope = 0.0, offset = 0.0; // least-squares P = offset + slope d over that fluid
  double max_interior_speed = 0.0;  // over that fluid
  double bottom_mean_vy = 0.0;      // mean v_y of the bottom fluid row (y0 < l0)
  std::size_t deep = 0, fluid_surface = 0;
};

// One step from rest; depth d = h - y0 from the initial position (the step
// moves a particle by ~g dt^2 = 1e-5 m = 1e-3 l0).
FirstStep firstStep(const std::vector<std::string>& overrides) {
  auto b = stillWater(overrides);
  Simulation& sim = *b.sim;
  const double l0 = sim.settings().l0, rho = 1000.0, g = 9.81, h = 0.3;
  const std::vector<Vec2> y0 = sim.particles().pos;  // by id = initial index (reordering starts at step 50)
  sim.step();
  const auto& p = sim.particles();
  FirstStep f;
  double sum_vy = 0.0, sd = 0.0, sp = 0.0, sdd = 0.0, sdp = 0.0;
  int n_bottom = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != Kind::Fluid) continue;
    f.fluid_surface += p.free_surface[i];
    const auto id = static_cast<std::size_t>(p.id[i]);
    const double depth = h - y0[id].y();
    if (y0[id].y() < l0) {
      sum_vy += p.vel[i].y();
      ++n_bottom;
    }
    if (depth <= 3.0 * l0) continue;
    ++f.deep;
    const double ref = rho * g * depth;
    f.max_abs_p_error = std::max(f.max_abs_p_error, std::abs(p.pressure[i] - ref));
    f.max_rel_p_error = std::max(f.max_rel_p_error, std::abs(p.pressure[i] - ref) / ref);
    f.max_interior_speed = std::max(f.max_interior_speed, p.vel[i].norm());
    sd += depth;
    sp += p.pressure[i];
    sdd += depth * depth;
    sdp += depth * p.pressure[i];
  }
  const double n = double(f.deep);
  f.slope = (n * sdp - sd * sp) / (n * sdd - sd * sd);
  f.offset = (sp - f.slope * sd) / n;
  f.bottom_mean_vy = sum_vy / n_bottom;
  return f;
}

}  // namespace

// Hydrostatic first step from rest (default solver: Tanaka-Masunaga source,
// Neumann dummies). Reference: P = rho g d, d = h - y, with the Dirichlet
// condition of eq 13 where it actually sits. With re = 3.1 l0 and
// beta = 0.97 eq 13 flags exactly the top two particle layers of a lattice
// (test_kernels, FreeSurface.BlockFlagsExactlyTheOuterLayers: layer 1 has
// n = 0.876 n0), so P = 0 is imposed on particle centres at depths 0.5 l0
// and 1.5 l0. Below them the column is hydrostatic from a level between the
// water line (offset 0) and the second layer's centre (offset
// -1.5 rho g l0): the bounds are those two reference values, not the
// measurement.
//  - fitted P = offset + slope d over the 1890 fluid particles deeper than
//    3 l0: offset in [-1.5, 0] rho g l0 (measured -1.33), slope within 2 %
//    of rho g (measured 1.0087; a uniform Dirichlet shift leaves the slope
//    alone, while a wrong factor in eq 6 -- d, lambda, n0 -- or in the
//    source's 1/dt scaling moves it by tens of percent);
//  - max |P - rho g d| < 1.5 rho g l0 + 2 % of rho g d at the bottom
//    (written 1.5 rho g l0 + 0.02 rho g h), measured 1.31 rho g l0;
//  - the step's gravity increment g dt must be cancelled by the correction:
//    max |u| of that fluid < 0.05 g dt (measured 0.013 g dt) and the bottom
//    row's mean v_y above -0.05 g dt (measured +0.006 g dt), i.e. 95 % of the
//    fall stopped where the wall condition is (the wrong wall treatment
//    below leaves 69 % of it).
//
// Regression of the wall treatment: with solver.dummy_pressure = none (cut
// stencils at the wall) the bottom row is not held up and falls; measured
// mean v_y = -0.69 g dt after the step, asserted < -0.2 g dt.
TEST(PressureEquation, HydrostaticFirstStepFromRest) {
  const double rho = 1000.0, g = 9.81, dt = 1e-3, l0 = 0.01;
  const auto f = firstStep({});
  std::printf("  neumann: %zu deep particles, %zu fluid on the surface; P = %.1f Pa + %.5f rho g d; "
              "max |P - rho g d| = %.3f rho g l0 (%.1f %% of rho g d); max |u| = %.4f g dt; "
              "bottom mean v_y = %+.4f g dt\n",
              f.deep, f.fluid_surface, f.offset, f.slope / (rho * g), f.max_abs_p_error / (rho * g * l0),
              100.0 * f.max_rel_p_error, f.max_interior_speed / (g * dt), f.bottom_mean_vy / (g * dt));
  EXPECT_GT(f.deep, 1500u);
  EXPECT_NEAR(f.slope / (rho * g), 1.0, 0.02);
  EXPECT_LE(f.offset, 0.0);
  EXPECT_GE(f.offset, -1.5 * rho * g * l0);
  EXPECT_LT(f.max_abs_p_error, 1.5 * rho * g * l0 + 0.02 * rho * g * 0.3);
  EXPECT_LT(f.max_interior_speed, 0.05 * g * dt);
  EXPECT_GT(f.bottom_mean_vy, -0.05 * g * dt);

  // Every source term: from rest, u* = g dt everywhere and (with the walls
  // seen as accelerated like the fluid) no source but the dummies' known
  // term, so each must give the same hydrostatic column.
  // (The standard source, eq 9 as written, is not among them: the first
  // predictor move compresses the bottom rows against the fixed wall by
  // g dt^2, and its 1/dt^2 turns that into a slope of 1.8 rho g.)
  for (const std::string src : {"higher_order", "error_compensating"}) {
    const auto s = firstStep({"solver.source=" + src});
    std::printf("  %s: P = %.1f Pa + %.5f rho g d; max |P - rho g d| = %.3f rho g l0\n", src.c_str(), s.offset,
                s.slope / (rho * g), s.max_abs_p_error / (rho * g * l0));
    EXPECT_NEAR(s.slope / (rho * g), 1.0, 0.02) << src;
    EXPECT_LT(s.max_abs_p_error, 1.5 * rho * g * l0 + 0.02 * rho * g * 0.3) << src;
    EXPECT_LT(s.max_interior_speed, 0.05 * g * dt) << src;
  }

  const auto n = firstStep({"solver.dummy_pressure=none"});
  std::printf("  none:    max |P - rho g d| = %.3f rho g l0, max |u| = %.4f g dt, bottom mean v_y = %+.4f g dt\n",
              n.max_abs_p_error / (rho * g * l0), n.max_interior_speed / (g * dt), n.bottom_mean_vy / (g * dt));
  EXPECT_LT(n.bottom_mean_vy, -0.2 * g * dt);
}

// solver.surface_depth: the free-surface particles carry rho |g| delta l0
// instead of 0 (and dry dummies with them), which moves eq 9's Dirichlet
// datum: the solution below must shift by exactly that constant (A of eq 9
// has zero row sums over unknowns and Dirichlet neighbours together, and
// the dummies' known terms are differences), and the velocities, which see
// pressure only through differences, must not change. One step from rest of
// still_water.ini with delta = 0.5 against delta = 0. Tolerances: 1e-3 rho g
// l0 on the shift (the solves stop at a relative residual of 1e-8 of a
// ~3 kPa field), 1e-6 g dt on the velocities.
//
// The same must hold with the solved surface (solver.free_surface_pressure
// = solved): there the datum enters through the air in the surface
// particles' rows (the kernel's empty part at rho |g| delta l0) and the dry
// dummies, and A's rows still sum to those Dirichlet couplings, so the
// shift is again exact. A row whose air term lost its known part would
// shift by less.
class SurfaceDatum : public ::testing::TestWithParam<const char*> {};

TEST_P(SurfaceDatum, SurfaceDepthShiftsTheDatumAndNothingElse) {
  const double rho = 1000.0, g = 9.81, dt = 1e-3, l0 = 0.01;
  const std::string mode = std::string("solver.free_surface_pressure=") + GetParam();
  auto a = stillWater({mode});
  auto b = stillWater({mode, "solver.surface_depth=0.5"});
  a.sim->step();
  b.sim->step();
  const auto& pa = a.sim->particles();
  const auto& pb = b.sim->particles();
  ASSERT_EQ(pa.size(), pb.size());
  std::size_t surface = 0, checked = 0;
  for (std::size_t i = 0; i < pa.size(); ++i) {
    ASSERT_EQ(pa.id[i], pb.id[i]);
    if (pa.role[i] == Role::Dummy) continue;
    EXPECT_NEAR(pb.pressure[i] - pa.pressure[i], 0.5 * rho * g * l0, 1e-3 * rho * g * l0) << "particle " << pa.id[i];
    EXPECT_NEAR((pb.vel[i] - pa.vel[i]).norm(), 0.0, 1e-6 * g * dt) << "particle " << pa.id[i];
    surface += pb.free_surface[i];
    ++checked;
  }
  EXPECT_GT(surface, 100u);
  EXPECT_GT(checked, 2000u);
}

INSTANTIATE_TEST_SUITE_P(PressureEquation, SurfaceDatum, ::testing::Values("dirichlet", "solved"));

// solver.free_surface_pressure = solved (pressure.hpp): the water's
// free-surface particles are unknowns too, and each one's row gets the air
// term c (n0_lap - sum_j w_ij) / rho on its diagonal, so
//  - the unknowns are every pressure-carrying particle but the dry wall
//    particles above the water, which keep the Dirichlet value;
//  - A stays symmetric (the air term is diagonal) and positive definite
//    (sparse Cholesky succeeds);
//  - a surface row's excess of diagonal over its off-diagonal sum is the
//    air term plus its dry dummies' couplings: checked exactly on the top
//    row away from the walls (no dummies within re_lap), from the
//    particles' positions after the step, to 2e-3 of the diagonal (the
//    matrix was built at the predicted positions, and the correction
//    moves a particle by about g dt^2 = 1e-3 l0 after it; the air term is
//    0.38 of the diagonal there);
//  - the surface particles' pressures come from the solve: positive under
//    the water's weight, not the Dirichlet 0.
TEST(PressureEquation, SolvedSurfaceRowsCarryTheAirTermAndKeepASymmetricDefiniteMatrix) {
  auto dir = stillWater();
  auto b = stillWater({"solver.free_surface_pressure=solved"});
  dir.sim->step();
  b.sim->step();
  const auto& p = b.sim->particles();
  const auto& ps = b.sim->pressureSolver();
  const SparseMatrixR& A = ps.matrix();
  std::size_t carriers = 0, surface = 0, dry_walls = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const bool on = carriesPressure(p.role[i]) && p.free_surface[i];
    carriers += carriesPressure(p.role[i]);
    surface += on;
    dry_walls += on && p.kind[i] != Kind::Fluid;
  }
  EXPECT_EQ(std::size_t(A.rows()), carriers - dry_walls);
  EXPECT_EQ(std::size_t(dir.sim->pressureSolver().matrix().rows()), carriers - surface);
  ASSERT_GT(surface - dry_walls, 100u);
  ASSERT_GT(dry_walls, 10u);  // the tank's walls above the water
  const SparseMatrixR At = A.transpose();
  const SparseMatrixR D = A - At;
  EXPECT_LT(D.nonZeros() ? maxAbs(D) / maxAbs(A) : 0.0, 1e-14);
  {
    const Eigen::SparseMatrix<double> Ac = A;
    Eigen::SimplicialLLT<Eigen::SparseMatrix<double>> llt(Ac);
    EXPECT_EQ(llt.info(), Eigen::Success);
  }
  const auto& kc = b.sim->kernel();
  const double c = 2.0 * kDim / (kc.lambda * kc.n0_lap);
  int checked = 0, positive = 0;
  double air_share = 0.0;
  const auto& rows = ps.unknownParticles();
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const std::size_t i = rows[r];
    if (!p.free_surface[i] || p.kind[i] != Kind::Fluid) continue;
    positive += p.pressure[i] > 0.0;
    if (p.pos[i].x() < 0.1 || p.pos[i].x() > 0.6 || p.pos[i].y() < 0.29) continue;  // top row, clear of walls
    double filled = 0.0;
    for (std::size_t j = 0; j < p.size(); ++j) {
      const double rr = (p.pos[j] - p.pos[i]).norm();
      if (j != i && rr < kc.re_lap) filled += weight(kc.type, rr, kc.re_lap);
    }
    double diag = 0.0, off = 0.0;
    for (SparseMatrixR::InnerIterator it(A, Eigen::Index(r)); it; ++it) (it.col() == Eigen::Index(r) ? diag : off) += it.value();
    const double air = c * std::max(0.0, kc.n0_lap - filled) / p.density[i];
    EXPECT_NEAR(diag + off, air, 2e-3 * diag) << "particle " << p.id[i];
    EXPECT_GT(air, 0.3 * diag) << "particle " << p.id[i];  // the top row misses the kernel's upper half
    air_share += air / diag;
    ++checked;
  }
  std::printf("  %zu unknowns (%zu water on the free surface; %zu dry wall particles not), %d top-row rows checked "
              "(air term %.3f of the diagonal), %d of the water's surface at P > 0\n",
              std::size_t(A.rows()), surface - dry_walls, dry_walls, checked, air_share / std::max(checked, 1), positive);
  EXPECT_GT(checked, 40);
  EXPECT_GT(positive, 100);
}

// The same datum on a passively moving solid (data/bodies_test, density
// 500 kg/m^3) in that water: each free-surface particle carries its own
// material's rho |g| delta l0, the body's half the water's. The water's value
// on the body's surface particles (the first version of the option) makes
// the body's pressure at every depth (rho - rho_b) |g| delta l0 too high
// against the water's, which sank the held barge's buoyancy 5 % short
// under the corrected gradient (docs/pressure.md). Exact to
// round-off: the value is assigned, not solved.
TEST(PressureEquation, SurfaceDepthCarriesEachMaterialsOwnWeight) {
  const double g = 9.81, l0 = 0.01, delta = 0.5;
  const std::string text = mps2d::testing::readBytes(dataPath("still_water.ini")) + "\n" +
                           mps2d::testing::readBytes(dataPath("bodies_test/barge_passive_solid.ini"));
  auto b = buildScene(parseScene(text, "still_water.ini + barge_passive_solid.ini", {"solver.surface_depth=0.5"}));
  b.sim->step();
  const auto& p = b.sim->particles();
  std::size_t body = 0, water = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.free_surface[i] || p.role[i] == Role::Dummy) continue;
    EXPECT_DOUBLE_EQ(p.pressure[i], p.density[i] * g * delta * l0) << kindName(p.kind[i]) << " particle " << p.id[i];
    body += p.kind[i] == Kind::Body;
    water += p.kind[i] == Kind::Fluid;
  }
  EXPECT_GT(body, 30u);  // the barge's dry top and sides
  EXPECT_GT(water, 30u);
}
