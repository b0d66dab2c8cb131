#pragma once
// The pressure Poisson equation, eq 9, discretised by the Laplacian model of
// eq 6 and solved by preconditioned conjugate gradients (section 2.5) or
// another solver picked by name (linear_solvers.hpp).
//
// Unknowns are the particles that carry pressure (fluid, wall, body surface)
// and are not on the free surface (eq 13: P = 0 there, a Dirichlet value).
// Dividing eq 9 by density and taking the pair density as the mean
// 2/(rho_i + rho_j) keeps the matrix symmetric when a passively moving solid
// of another density is in the system; with one density it is eq 9 exactly.
//
//   A P = b,  A_ij = -c w_ij 2/(rho_i+rho_j),  A_ii = sum_j c w_ij 2/(rho_i+rho_j) + alpha/dt^2,
//   c = 2d/(lambda n0_lap)   (eq 6),
//
// -A is the discrete Laplacian, so A is symmetric positive definite as soon
// as every connected cluster of unknowns touches the free surface.
//
// Source terms b (selectable by name):
//  - "standard"         eq 9:  b_i = relaxation (n*_i - n0)/(n0 dt^2); the seed has
//                       relaxation = 1; Koshizuka's reference code uses 0.2, which
//                       keeps the projection from overshooting on short-wave modes
//  - "tanaka_masunaga"  Tanaka & Masunaga (2010), J. Comput. Phys. 229, 4279:
//                       b_i = -div(u*)_i/dt + gamma (n*_i - n0)/(n0 dt^2);
//                       the velocity-divergence term smooths the pressure,
//                       the small density term (gamma ~ 0.01-0.1) stops drift.
//  - "higher_order"     Khayyer & Gotoh (2009), Coastal Eng. 56, 419 ("HS"):
//                       b_i = (Dn_i/Dt)/(n0 dt) + gamma (n*_i - n0)/(n0 dt^2),
//                       Dn/Dt the exact time derivative of eq 5 for u* at the
//                       predicted positions (numberDensityRate) in place of
//                       (n* - n0)/dt; gamma = 0 is HS as published.
//  - "error_compensating" Khayyer & Gotoh (2011), J. Comput. Phys. 230, 3093
//                       ("HS + ECS"): the higher-order source with gamma
//                       replaced by error-dependent weights,
//                       b_i = (1 + |e_i|) (Dn_i/Dt)/(n0 dt) + |dt (Dn_i/Dt)/n0| e_i/dt^2,
//                       e_i = (n_i - n0)/n0: the density error and its rate
//                       each scale the other's correction, so a particle with
//                       neither gets the plain HS. Khayyer & Gotoh take e and
//                       Dn/Dt of step k; here both are of the predicted state
//                       (n*, u*), one predictor move (dt u*) later.
// Compressibility (Ikeda, Koshizuka, Oka & Ohno 2001, "Numerical analysis of
// jet injection behavior for fuel-coolant interaction using particle
// method", J. Nucl. Sci. Technol. 38, 174): the term -(rho alpha/dt^2) P is
// added to the left of eq 9, i.e. alpha/dt^2 on A's diagonal, which makes A
// strictly diagonally dominant and damps the pressure oscillation.
#include <Eigen/SparseCore>
#include <memory>
#include <string>
#include <vector>

#include "kernel.hpp"
#include "linear_solvers.hpp"
#include "neighbors.hpp"
#include "operators.hpp"
#include "particles.hpp"

namespace mps2d {

enum class SourceTerm { Standard, TanakaMasunaga, HigherOrder, ErrorCompensating };
SourceTerm sourceTermFromName(const std::string& name);  ///< throws std::invalid_argument
std::vector<std::string> sourceTermNames();
const char* sourceTermName(SourceTerm s);  ///< the scene-file name of s

/// Values of solver.linear_solver: "auto" (picks at the first solve of a run,
/// by its number of unknowns: cg_amg for large systems, where its N-independent
/// iteration count wins, cg_jacobi for small ones, where the multigrid set-up
/// and hypre's MPI start-up cost more than they save) and every name of
/// linearSolverNames().
std::vector<std::string> pressureSolverChoices();

struct PressureSettings {
  SourceTerm source = SourceTerm::TanakaMasunaga;
  double relaxation = 1.0;        ///< factor on the standard source (1: eq 9 as written) [-]
  double gamma = 0.01;            ///< weight of the density term in the tanaka_masunaga and higher_order sources [-]
  double compressibility = 0.0;   ///< alpha of Ikeda et al. [1/Pa]
  /// How alpha enters eq 9. false ("ikeda", Ikeda et al. 2001): only
  /// (alpha/dt^2) P^{n+1} on the diagonal, so every pressure, hydrostatic
  /// ones too, is pulled toward 0 by a share that grows as 1/dt^2. true
  /// ("continuity"): the linearised continuity equation with rho =
  /// rho0 (1 + alpha P), alpha (P^{n+1} - P^n)/dt + div u^{n+1} = 0, which
  /// adds (alpha/dt^2) P^n to the right-hand side as well: a pressure that
  /// does not change in time is the incompressible one at any dt, and only
  /// a pressure that jumps within a few steps (an impact) is cushioned, over
  /// the time sound crosses the particles (docs/pressure.md).
  bool compressibility_continuity = false;
  double cg_tolerance = 1e-8;     ///< relative residual |b - A P| / |b|, for every linear solver
  int cg_max_iterations = 2000;
  std::string linear_solver = "auto";       ///< "auto" or one of linearSolverNames()
  std::size_t auto_amg_unknowns = 4000;     ///< "auto": cg_amg from this many unknowns, else cg_jacobi
  double amg_strong_threshold = 0.5;        ///< BoomerAMG theta, for cg_amg
  int amg_reuse_steps = 10;                 ///< cg_amg: steps one hierarchy serves at most
  double amg_rebuild_growth = 1.5;          ///< cg_amg: rebuild when iterations grow by this factor
  bool amg_threaded_cycle = true;           ///< cg_amg: our threaded V-cycle (true) or hypre's (false)
  bool clip_negative = true;      ///< P < 0 -> 0 after the solve
  /// Free-surface particles (eq 13) carry rho_i times this, not 0:
  /// |g| delta l0 puts P = 0 a depth delta l0 above their centres, under
  /// the weight of their own material (solver.surface_depth; the Simulation
  /// sets it). Their own density, not the water's: a passive body's surface
  /// particle stands delta l0 below the body's own surface, and the water's
  /// value there overstates the body's pressure at every depth by
  /// (rho - rho_b) |g| delta l0, which sinks the body by delta l0 (1 -
  /// rho_b/rho) (docs/pressure.md) [Pa per kg/m^3 = m^2/s^2].
  double surface_head = 0.0;
  /// Free-surface particles' pressure (solver.free_surface_pressure).
  /// false ("dirichlet", eq 13): P = rho surface_head, not an unknown.
  /// true ("solved"): the water's (Kind::Fluid; walls and bodies keep the
  /// Dirichlet value) are unknowns of eq 9 too. The part of their
  /// Laplacian kernel (eq 6) that no particle fills, n0_lap - sum_j w_ij,
  /// is taken as air at the Dirichlet value, and their source is the
  /// source's rate term alone: their number density is short of n0 by
  /// the kernel's truncation, not by compression, so the density term
  /// would pull them below zero. This gives the surface row a pressure
  /// that resists its own compression (docs/pressure.md).
  bool surface_solved = false;
};

struct PressureReport {
  std::size_t unknowns = 0;
  int iterations = 0;
  double residual = 0.0;  ///< relative residual reached
  bool converged = true;
  double setup_seconds = 0.0;   ///< preconditioner set-up / factorisation, part of the solve's time
  bool pattern_reused = false;  ///< the solver reused the last step's symbolic analysis
};

class PressureSolver {
 public:
  /// Assembles A and b at the particles' current (predicted) positions.
  /// Needs p.number_density and p.free_surface of this step; u* in p.vel.
  void assemble(const Particles& p, const NeighborList& nb, const KernelConstants& kc,
                const PressureSettings& s, const DummyPressure& dummies, double dt);
  /// Solves with s.linear_solver (for "auto", chosen at the first solve and
  /// kept for the run), the previous pressure as initial guess;
  /// writes p.pressure (zero on the free surface and on dummies). Throws
  /// std::invalid_argument for an unknown solver name.
  PressureReport solve(Particles& p, const PressureSettings& s);

  /// The linear solver's kept set-up work (LinearSolver::saveState), under "sim.pressure_solver.".
  void saveState(Checkpoint& c) const;
  void restoreState(const Checkpoint& c);

  const SparseMatrixR& matrix() const { return A_; }
  const Eigen::VectorXd& rhs() const { return b_; }
  /// Particle index of each unknown.
  const std::vector<std::size_t>& unknownParticles() const { return particle_of_row_; }
  /// The linear solver in use (empty before the first solve).
  const std::string& linearSolverInUse() const { return solver_name_; }

 private:
  SparseMatrixR A_;
  Eigen::VectorXd b_, x_;
  /// Rows of eq 9 for the particles that carry an unknown pressure.
  void numberUnknowns(const Particles& p, const PressureSettings& s);
  /// The assembled rows (room cap[r] for row r, nnz[r + 1] used) into A.
  void packRows(const std::vector<std::size_t>& cap, std::vector<int>& nnz);
  std::vector<long> row_of_;
  std::vector<std::size_t> particle_of_row_;
  RowKeys key_of_row_;  ///< particle id of each unknown: lets cg_amg map a kept hierarchy onto new rows
  std::vector<double> div_;      ///< div(u*) (tanaka_masunaga) or Dn/Dt (higher_order, error_compensating)
  std::vector<int> col_tmp_;     ///< assembly scratch: rows before packing
  std::vector<double> val_tmp_;
  std::string requested_;    ///< s.linear_solver the solver was made for ("auto" or a name)
  std::string solver_name_;  ///< the solver in use
  std::unique_ptr<LinearSolver> solver_;  ///< kept across steps: it may reuse set-up work
};

}  // namespace mps2d
