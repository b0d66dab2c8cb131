#include "pressure.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "checkpoint.hpp"
#include "operators.hpp"

namespace mps2d {

namespace {
constexpr std::pair<SourceTerm, const char*> kSources[] = {{SourceTerm::Standard, "standard"},
                                                          {SourceTerm::TanakaMasunaga, "tanaka_masunaga"},
                                                          {SourceTerm::HigherOrder, "higher_order"},
                                                          {SourceTerm::ErrorCompensating, "error_compensating"}};
}  // namespace

SourceTerm sourceTermFromName(const std::string& name) {
  for (const auto& [s, n] : kSources)
    if (name == n) return s;
  std::string valid;
  for (const auto& [s, n] : kSources) valid += std::string(valid.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown source term '" + name + "'; valid names are: " + valid);
}

std::vector<std::string> sourceTermNames() {
  std::vector<std::string> v;
  for (const auto& [s, n] : kSources) v.emplace_back(n);
  return v;
}

const char* sourceTermName(SourceTerm s) {
  for (const auto& [t, n] : kSources)
    if (t == s) return n;
  return "?";
}

std::vector<std::string> pressureSolverChoices() {
  std::vector<std::string> v{"auto"};
  for (const auto& n : linearSolverNames()) v.push_back(n);
  return v;
}

namespace {
/// A free-surface particle whose pressure eq 9 solves (solver.free_surface_pressure
/// = solved): water only. A dry wall, hull or passive-solid particle stays at the
/// Dirichlet value: it is in air, and a rate term there would load a body that flies.
bool solvedSurface(const Particles& p, const PressureSettings& s, std::size_t i) {
  return s.surface_solved && p.free_surface[i] && p.kind[i] == Kind::Fluid;
}
}  // namespace

namespace {

/// b_i of the source picked (header): dn the density deviation's term of eq 9.
double sourceTerm(const PressureSettings& s, const Particles& p, const KernelConstants& kc,
                  const std::vector<double>& div, std::size_t i, double dt) {
  const double dn = p.free_surface[i] ? 0.0 : (p.number_density[i] - kc.n0) / (kc.n0 * dt * dt);  // (header)
  switch (s.source) {
    case SourceTerm::Standard: return s.relaxation * dn;
    case SourceTerm::TanakaMasunaga: return -div[i] / dt + s.gamma * dn;
    case SourceTerm::HigherOrder: return div[i] / (kc.n0 * dt) + s.gamma * dn;
    case SourceTerm::ErrorCompensating: {
      const double e = (p.number_density[i] - kc.n0) / kc.n0;
      const double hs = div[i] / (kc.n0 * dt);
      return (1.0 + std::abs(e)) * hs + std::abs(dt * div[i] / kc.n0) * dn;
    }
  }
  return 0.0;
}

/// Insertion sort by column: the search lists a particle's neighbours cell
/// by cell and the fluid is kept in cell order (Simulation's reordering), so
/// a row is nearly sorted and this is close to one pass.
void sortByColumn(std::vector<std::pair<int, double>>& row) {
  for (std::size_t a = 1; a < row.size(); ++a) {
    const auto e = row[a];
    std::size_t b = a;
    for (; b > 0 && row[b - 1].first > e.first; --b) row[b] = row[b - 1];
    row[b] = e;
  }
}

/// One row of eq 9 (the Laplacian of eq 6 with the density of each pair,
/// dummies by the Neumann condition, free-surface neighbours at their
/// Dirichlet value).
struct RowAssembly {
  const Particles& p;
  const NeighborList& nb;
  const KernelConstants& kc;
  const PressureSettings& s;
  const DummyPressure& dummies;
  const std::vector<long>& row_of;
  double c;            ///< 2 d / (lambda n0) of eq 6
  double diag_extra;   ///< the compressibility's alpha / dt^2
  double known_extra;  ///< its P^n part in the continuity form

  /// Particle i's row (row r): its coefficients into `row`, sorted by
  /// column, and the known part of the right-hand side. `pinned` when i has
  /// no neighbour: an unknown with none would make A singular, so its row is
  /// P_i = 0.
  double operator()(std::size_t i, std::size_t r, std::vector<std::pair<int, double>>& row, bool& pinned) const {
    row.clear();
    double diag = diag_extra, known = known_extra * p.pressure[i];
    double filled = 0.0;  // sum_j w_ij over every neighbour: the kernel's part particles fill
    for (std::size_t k = nb.begin(i); k < nb.end(i); ++k) {
      const auto j = nb.index[k];
      // The stored distance decides: w = 0 from re_lap on (no position is read).
      const double w = weight(kc.type, nb.dist[k], kc.re_lap);
      if (w <= 0.0) continue;
      filled += w;
      const bool dummy = !carriesPressure(p.role[j]);
      if (dummy && !dummies.neumann) continue;
      const double a = c * w * 2.0 / (p.density[i] + p.density[j]);
      if (dummy) {
        if (dummies.dry(p, j)) {
          diag += a;  // P_j the free surface's value
          known += a * dummies.surfacePressure(p, j);
        } else {
          // a (P_i - P_j) with P_j - P_i known: moves to the right-hand side.
          known += a * dummies.differenceFrom(p, i, j);
        }
        continue;
      }
      diag += a;  // a free-surface neighbour contributes its Dirichlet value
      if (row_of[j] >= 0)
        row.emplace_back(static_cast<int>(row_of[j]), -a);
      else
        known += a * s.surface_head * p.density[j];
    }
    if (p.free_surface[i]) {
      // Solved surface (header): the empty part of the kernel is air at the Dirichlet value.
      const double a = c * std::max(0.0, kc.n0_lap - filled) / p.density[i];
      diag += a;
      known += a * s.surface_head * p.density[i];
    }
    pinned = diag <= 0.0;
    if (pinned) diag = 1.0;
    row.emplace_back(static_cast<int>(r), diag);
    sortByColumn(row);
    return known;
  }
};

}  // namespace

void PressureSolver::numberUnknowns(const Particles& p, const PressureSettings& s) {
  const std::size_t N = p.size();
  row_of_.assign(N, -1);
  particle_of_row_.clear();
  key_of_row_.clear();
  for (std::size_t i = 0; i < N; ++i)
    if (carriesPressure(p.role[i]) && (!p.free_surface[i] || solvedSurface(p, s, i))) {
      row_of_[i] = static_cast<long>(particle_of_row_.size());
      particle_of_row_.push_back(i);
      key_of_row_.push_back(p.id[i]);
    }
}

void PressureSolver::assemble(const Particles& p, const NeighborList& nb, const KernelConstants& kc,
                              const PressureSettings& s, const DummyPressure& dummies, double dt) {
  nb.requireDistances("the pressure equation's assembly");
  numberUnknowns(p, s);
  const std::size_t M = particle_of_row_.size();
  const double diag_extra = s.compressibility / (dt * dt);
  // The continuity form's alpha P^n / dt^2 (header); P^n is the pressure this
  // particle carried at the end of the last step.
  const RowAssembly assembleRow{p, nb, kc, s, dummies, row_of_, 2.0 * kDim / (kc.lambda * kc.n0_lap),  // eq 6
                                diag_extra, s.compressibility_continuity ? diag_extra : 0.0};

  if (s.source != SourceTerm::Standard) {
    const bool shift = dummies.neumann;
    const Vec2 g_dt = shift ? Vec2(dt * dummies.gravity) : Vec2::Zero();
    if (s.source == SourceTerm::TanakaMasunaga)
      velocityDivergence(p, nb, kc, g_dt, shift ? dt : 0.0, div_);
    else
      numberDensityRate(p, nb, kc, g_dt, shift ? dt : 0.0, div_);
  }

  // One pass over the neighbour list writes every row into room for all its
  // neighbours (row r of particle i starts at cap[r], the sum of the list
  // lengths before it); a copy then packs the rows into A's compressed
  // storage. Each row is sorted by column as Eigen's storage needs.
  std::vector<std::size_t> cap(M + 1, 0);
  for (std::size_t r = 0; r < M; ++r) {
    const std::size_t i = particle_of_row_[r];
    cap[r + 1] = cap[r] + (nb.end(i) - nb.begin(i)) + 1;
  }
  col_tmp_.resize(cap[M]);
  val_tmp_.resize(cap[M]);
  std::vector<int> nnz(M + 1, 0);
  b_.resize(static_cast<Eigen::Index>(M));
#pragma omp parallel
  {
    std::vector<std::pair<int, double>> row;
#pragma omp for schedule(static)
    for (std::size_t r = 0; r < M; ++r) {
      const std::size_t i = particle_of_row_[r];
      bool pinned = false;
      const double known = assembleRow(i, r, row, pinned);
      std::size_t at = cap[r];
      for (const auto& [col, v] : row) {
        col_tmp_[at] = col;
        val_tmp_[at] = v;
        ++at;
      }
      nnz[r + 1] = static_cast<int>(row.size());
      b_[static_cast<Eigen::Index>(r)] = pinned ? 0.0 : known + sourceTerm(s, p, kc, div_, i, dt);
    }
  }
  packRows(cap, nnz);
}

void PressureSolver::packRows(const std::vector<std::size_t>& cap, std::vector<int>& nnz) {
  const std::size_t M = particle_of_row_.size();
  for (std::size_t r = 0; r < M; ++r) nnz[r + 1] += nnz[r];
  A_.resize(static_cast<Eigen::Index>(M), static_cast<Eigen::Index>(M));
  A_.resizeNonZeros(nnz[M]);
  std::copy(nnz.begin(), nnz.end(), A_.outerIndexPtr());
  int* inner = A_.innerIndexPtr();
  double* val = A_.valuePtr();
#pragma omp parallel for schedule(static)
  for (std::size_t r = 0; r < M; ++r) {
    const auto len = static_cast<std::size_t>(nnz[r + 1] - nnz[r]);
    std::copy_n(col_tmp_.begin() + static_cast<long>(cap[r]), len, inner + nnz[r]);
    std::copy_n(val_tmp_.begin() + static_cast<long>(cap[r]), len, val + nnz[r]);
  }
}

PressureReport PressureSolver::solve(Particles& p, const PressureSettings& s) {
  PressureReport rep;
  const std::size_t M = particle_of_row_.size();
  rep.unknowns = M;
  x_.resize(static_cast<Eigen::Index>(M));
  for (std::size_t r = 0; r < M; ++r) x_[static_cast<Eigen::Index>(r)] = p.pressure[particle_of_row_[r]];
  if (!solver_ || requested_ != s.linear_solver) {
    // Measured crossover (docs/benchmarks.md): cg_amg is faster per step from
    // about 3,000 unknowns on; below that its set-up does not pay.
    solver_name_ = s.linear_solver != "auto" ? s.linear_solver
                   : M >= s.auto_amg_unknowns ? "cg_amg"
                                              : "cg_jacobi";
    solver_ = makeLinearSolver(solver_name_);
    requested_ = s.linear_solver;
  }
  if (M > 0) {
    const LinearSolverSettings ls{s.cg_tolerance, s.cg_max_iterations, s.amg_strong_threshold, s.amg_reuse_steps,
                                  s.amg_rebuild_growth, s.amg_threaded_cycle};
    const LinearSolveReport r = solver_->solve(A_, b_, x_, ls, key_of_row_);
    rep.iterations = r.iterations;
    rep.residual = r.residual;
    rep.converged = r.converged && x_.allFinite();
    rep.setup_seconds = r.setup_seconds;
    rep.pattern_reused = r.pattern_reused;
  }
  for (std::size_t i = 0; i < p.size(); ++i)
    p.pressure[i] = carriesPressure(p.role[i]) && p.free_surface[i] ? s.surface_head * p.density[i] : 0.0;
  for (std::size_t r = 0; r < M; ++r) {
    const double v = x_[static_cast<Eigen::Index>(r)];
    p.pressure[particle_of_row_[r]] = (s.clip_negative && v < 0.0) ? 0.0 : v;
  }
  return rep;
}

void PressureSolver::saveState(Checkpoint& c) const {
  if (!solver_) return;
  c.putString("sim.pressure_solver.name", solver_name_);
  c.putString("sim.pressure_solver.requested", requested_);
  solver_->saveState(c, "sim.pressure_solver.");
}

void PressureSolver::restoreState(const Checkpoint& c) {
  solver_.reset();
  solver_name_.clear();
  requested_.clear();
  if (!c.has("sim.pressure_solver.name")) return;
  const std::string name = c.getString("sim.pressure_solver.name");
  try {
    solver_ = makeLinearSolver(name);
  } catch (const std::invalid_argument& e) {
    c.fail(e.what());
  }
  solver_->restoreState(c, "sim.pressure_solver.");
  solver_name_ = name;
  requested_ = c.getString("sim.pressure_solver.requested");
}

}  // namespace mps2d
