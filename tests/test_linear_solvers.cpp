// The pressure solve's linear solvers (core/linear_solvers.{hpp,cpp}):
// every option of solver.linear_solver gives the default's pressure to the
// solve tolerance, and a bad name is an error that lists the valid ones.
//
// The system is the pressure equation of the Koshizuka & Oka dam break
// (data/dambreak_ko1996.ini, 1,632 particles, l0 = a/20; about 740 unknowns) after 20 steps, when
// the column is collapsing and the free surface is not flat. Reference: the
// same system solved by a dense-free sparse LDL^T (Eigen's SimplicialLDLT),
// i.e. to round-off. With |b - A x| <= tol |b| (tol = 1e-10 here) the error is
// bounded by cond(A) tol; the tests ask for 1e-8 of the largest pressure
// (100 tol; the solvers reach 2e-11 or better), and fail for a solver that
// stops early (a tolerance of 1e-3 leaves errors above 1e-6, checked below).
#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "app/scene.hpp"

// cg_amg starts MPI: LeakSanitizer off for this executable (see the header).
#include "lsan_off_for_mpi.hpp"

using namespace mps2d;

namespace {

std::string dataPath(const std::string& f) { return std::string(MPS2D_SOURCE_DIR) + "/data/" + f; }

BuiltScene collapsingColumn(const std::vector<std::string>& overrides = {}) {
  BuiltScene b = buildScene(readScene(dataPath("dambreak_ko1996.ini"), overrides));
  for (int i = 0; i < 20; ++i) b.sim->step();
  return b;
}

double maxAbsDiff(const Eigen::VectorXd& a, const Eigen::VectorXd& b) { return (a - b).cwiseAbs().maxCoeff(); }

double relResidual(const SparseMatrixR& A, const Eigen::VectorXd& b, const Eigen::VectorXd& x) {
  return (b - A * x).norm() / b.norm();
}

struct System {
  SparseMatrixR A;
  Eigen::VectorXd b, exact;
};

// Built once: the 20 steps are most of this test's time.
const System& collapsingColumnSystem() {
  static const System sys = [] {
  BuiltScene sc = collapsingColumn();
  System s{sc.sim->pressureSolver().matrix(), sc.sim->pressureSolver().rhs(), {}};
  Eigen::SparseMatrix<double> Ac = s.A;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(Ac);
  EXPECT_EQ(ldlt.info(), Eigen::Success);
  s.exact = ldlt.solve(s.b);
  return s;
  }();
  return sys;
}

}  // namespace

TEST(LinearSolvers, EverySolverGivesTheDirectSolutionToTheTolerance) {
  const System& sys = collapsingColumnSystem();
  ASSERT_GT(sys.A.rows(), 500);
  const double pmax = sys.exact.cwiseAbs().maxCoeff();
  ASSERT_GT(pmax, 100.0);  // a real pressure field [Pa], not a trivial one
  LinearSolverSettings ls;
  ls.tolerance = 1e-10;
  for (const auto& name : linearSolverNames()) {
    auto solver = makeLinearSolver(name);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(sys.b.size());
    const LinearSolveReport r = solver->solve(sys.A, sys.b, x, ls);
    EXPECT_TRUE(r.converged) << name;
    EXPECT_LE(relResidual(sys.A, sys.b, x), 1.01e-10) << name;
    EXPECT_LE(r.residual, 1.01e-10) << name;
    const double err = maxAbsDiff(x, sys.exact) / pmax;
    EXPECT_LE(err, 1e-8) << name;
    std::printf("  %-10s iterations %4d, residual %.2e, max |P - P_direct| / max P = %.2e\n", name.c_str(),
                r.iterations, relResidual(sys.A, sys.b, x), err);
  }
}

TEST(LinearSolvers, ALooseToleranceIsSeenByTheComparison) {
  // The checks here can fail: stopping CG at 1e-3 leaves an error well above 1e-8.
  const System& sys = collapsingColumnSystem();
  LinearSolverSettings ls;
  ls.tolerance = 1e-3;
  auto solver = makeLinearSolver("cg_jacobi");
  Eigen::VectorXd x = Eigen::VectorXd::Zero(sys.b.size());
  solver->solve(sys.A, sys.b, x, ls);
  EXPECT_GT(maxAbsDiff(x, sys.exact) / sys.exact.cwiseAbs().maxCoeff(), 1e-6);
}

TEST(LinearSolvers, EveryOptionGivesTheDefaultPressureInTheStep) {
  // From one state (20 default steps), one more step with each solver: the
  // particle pressures agree with the default's to the tolerance of the solve.
  // Every run starts from a new Simulation on a copy of the particles, so all
  // take the same path and only the linear solver differs.
  BuiltScene start = collapsingColumn({"solver.cg_tolerance=1e-10"});
  auto stepWith = [&](const std::string& name, StepReport& r) {
    SimulationSettings set = start.sim->settings();
    set.pressure.linear_solver = name;
    Simulation sim(set, start.sim->particles());
    r = sim.step();
    return sim.particles().pressure;
  };
  StepReport r_ref;
  const std::vector<double> p_ref = stepWith("cg_jacobi", r_ref);
  ASSERT_TRUE(r_ref.pressure.converged);
  const double pmax = *std::max_element(p_ref.begin(), p_ref.end());
  ASSERT_GT(pmax, 100.0);
  for (const auto& name : linearSolverNames()) {
    StepReport r;
    const std::vector<double> p = stepWith(name, r);
    EXPECT_TRUE(r.pressure.converged) << name;
    ASSERT_EQ(p.size(), p_ref.size());
    double worst = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) worst = std::max(worst, std::abs(p[i] - p_ref[i]));
    EXPECT_LE(worst / pmax, 1e-8) << name;
    std::printf("  %-10s max |P - P_cg_jacobi| / max P = %.2e after one step (%d iterations)\n", name.c_str(),
                worst / pmax, r.pressure.iterations);
  }
}

TEST(LinearSolvers, PatternWorkIsReusedOnlyForTheSamePattern) {
  const System& sys = collapsingColumnSystem();
  LinearSolverSettings ls;
  ls.tolerance = 1e-10;
  for (const std::string name : {"cholmod", "cg_ichol"}) {
    auto solver = makeLinearSolver(name);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(sys.b.size());
    EXPECT_FALSE(solver->solve(sys.A, sys.b, x, ls).pattern_reused) << name;
    // Same pattern, other values (a compressibility-like diagonal shift).
    SparseMatrixR A2 = sys.A;
    for (Eigen::Index r = 0; r < A2.rows(); ++r) A2.coeffRef(r, r) *= 1.5;
    Eigen::VectorXd x2 = Eigen::VectorXd::Zero(sys.b.size());
    const LinearSolveReport r2 = solver->solve(A2, sys.b, x2, ls);
    EXPECT_TRUE(r2.pattern_reused) << name;
    EXPECT_LE(relResidual(A2, sys.b, x2), 1.01e-10) << name;
    // Another pattern (a smaller system): analysed afresh, still solved.
    const Eigen::Index n = sys.A.rows() - 10;
    SparseMatrixR A3 = sys.A.topLeftCorner(n, n);
    const Eigen::VectorXd b3 = sys.b.head(n);
    Eigen::VectorXd x3 = Eigen::VectorXd::Zero(n);
    const LinearSolveReport r3 = solver->solve(A3, b3, x3, ls);
    EXPECT_FALSE(r3.pattern_reused) << name;
    EXPECT_LE(relResidual(A3, b3, x3), 1.01e-10) << name;
  }
}

TEST(LinearSolvers, SolvesAreBitReproducible) {
  const System& sys = collapsingColumnSystem();
  LinearSolverSettings ls;
  for (const auto& name : linearSolverNames()) {
    Eigen::VectorXd x1 = Eigen::VectorXd::Zero(sys.b.size()), x2 = x1;
    makeLinearSolver(name)->solve(sys.A, sys.b, x1, ls);
    makeLinearSolver(name)->solve(sys.A, sys.b, x2, ls);
    EXPECT_TRUE(x1 == x2) << name;  // bitwise: same input, same thread count, same numbers
  }
}

TEST(LinearSolvers, UnknownNameListsTheValidOnes) {
  try {
    makeLinearSolver("gmres");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("'gmres'"), std::string::npos) << m;
    for (const auto& n : linearSolverNames()) EXPECT_NE(m.find(n), std::string::npos) << m;
  }
  try {
    readScene(dataPath("dambreak_ko1996.ini"), {"solver.linear_solver=gmres"});
    FAIL() << "no exception";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("solver.linear_solver"), std::string::npos) << m;
    EXPECT_NE(m.find("gmres"), std::string::npos) << m;
    for (const auto& n : linearSolverNames()) EXPECT_NE(m.find(n), std::string::npos) << m;
  }
}

// cg_amg with a kept hierarchy (solver.amg_reuse_steps): the hierarchy of one
// matrix preconditions the next, mapped by row keys; rows the old matrix did
// not have get the Jacobi preconditioner. The preconditioner stays SPD, so CG
// must still reach the tolerance on a matrix whose rows are other particles
// in another order; and a hierarchy is reused only up to amg_reuse_steps.
TEST(LinearSolvers, AmgHierarchyIsReusedAcrossChangedRowsAndStillConverges) {
  const System& sys = collapsingColumnSystem();
  const Eigen::Index n = sys.A.rows();
  RowKeys keys(static_cast<std::size_t>(n));
  for (Eigen::Index r = 0; r < n; ++r) keys[static_cast<std::size_t>(r)] = 1000 + r;
  LinearSolverSettings ls;
  ls.tolerance = 1e-10;
  ls.amg_reuse_steps = 3;
  ls.amg_rebuild_growth = 100.0;
  auto solver = makeLinearSolver("cg_amg");
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  const LinearSolveReport r1 = solver->solve(sys.A, sys.b, x, ls, keys);
  EXPECT_FALSE(r1.pattern_reused);
  // The next "step": the first 20 rows gone (now free surface, say), the
  // rest reversed in order, and a diagonal shift.
  const Eigen::Index m = n - 20;
  std::vector<Eigen::Triplet<double>> t;
  for (Eigen::Index r = 20; r < n; ++r)
    for (SparseMatrixR::InnerIterator it(sys.A, r); it; ++it)
      if (it.col() >= 20) t.emplace_back(n - 1 - r, n - 1 - it.col(), it.value() * (r == it.col() ? 1.2 : 1.0));
  SparseMatrixR A2(m, m);
  A2.setFromTriplets(t.begin(), t.end());
  Eigen::VectorXd b2(m);
  RowKeys keys2(static_cast<std::size_t>(m));
  for (Eigen::Index r = 20; r < n; ++r) {
    b2[n - 1 - r] = sys.b[r];
    keys2[static_cast<std::size_t>(n - 1 - r)] = keys[static_cast<std::size_t>(r)];
  }
  keys2[0] = 5;  // one row no earlier matrix had: Jacobi on it
  for (int step = 2; step <= 4; ++step) {
    Eigen::VectorXd x2 = Eigen::VectorXd::Zero(m);
    const LinearSolveReport r2 = solver->solve(A2, b2, x2, ls, keys2);
    EXPECT_TRUE(r2.converged) << step;
    EXPECT_LE(relResidual(A2, b2, x2), 1.01e-10) << step;
    // Solves 2 and 3 reuse the first hierarchy; the 4th would be its 4th
    // solve (> amg_reuse_steps = 3), so it is rebuilt.
    EXPECT_EQ(r2.pattern_reused, step <= 3) << step;
    std::printf("  solve %d: %d iterations, hierarchy %s\n", step, r2.iterations,
                r2.pattern_reused ? "reused" : "rebuilt");
  }
  // Without keys nothing is reused.
  Eigen::VectorXd x3 = Eigen::VectorXd::Zero(m);
  EXPECT_FALSE(solver->solve(A2, b2, x3, ls).pattern_reused);
}
