#pragma once
// One multigrid V-cycle on a given hierarchy, run by our own loops so that it
// is threaded and gives the same numbers at every thread count.
//
// Why: hypre's BoomerAMG set-up builds a good hierarchy (its coarsening and
// interpolation, Henson & Yang 2002), but Debian's libHYPRE is built without
// OpenMP, so its cycle runs on one thread, and it was 35 % of a 2-thread step
// of the large dam break (docs/benchmarks.md). The cycle itself
// is simple: this class takes the hierarchy's matrices A_l and prolongations
// P_l and applies
//   pre-smooth (forward), r = b - A x, b_{l+1} = P^T r, recurse,
//   x += P x_{l+1}, post-smooth (backward),
// with an exact (dense Cholesky) solve on the coarsest level.
//
// The smoother is hybrid l1-Gauss-Seidel (Baker, Falgout, Kolev & Yang 2011,
// "Multigrid smoothers for ultraparallel computing", SIAM J. Sci. Comput.
// 33, 2864): the rows are cut into kBlocks fixed blocks; within a block it is
// Gauss-Seidel, across blocks it reads the values from before the sweep, and
// each row's diagonal is increased by the absolute values of its entries
// outside its block, which makes every sweep convergent for an SPD matrix.
// The blocks do not depend on the thread count (a thread takes whole
// blocks), so neither does the answer. Forward on the way down and backward
// on the way up, the cycle is a symmetric positive definite operator, as CG
// needs.
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

namespace mps2d {

using SparseMatrixR = Eigen::SparseMatrix<double, Eigen::RowMajor>;

class ThreadedVCycle {
 public:
  /// Blocks of the smoother on a level of at least kBlocks * kMinBlockRows
  /// rows; smaller levels have fewer blocks (at least one).
  static constexpr int kBlocks = 8;
  static constexpr int kMinBlockRows = 256;

  /// A[l] the matrix of level l (A[0] the finest), P[l] the prolongation
  /// from level l + 1 to level l (A[l].rows() x A[l + 1].rows()); one fewer
  /// P than A. Throws std::invalid_argument for mismatched sizes and
  /// std::runtime_error when the coarsest matrix is not positive definite.
  void build(std::vector<SparseMatrixR> A, std::vector<SparseMatrixR> P);
  bool empty() const { return levels_.empty(); }
  Eigen::Index rows() const { return levels_.empty() ? 0 : levels_[0].A.rows(); }
  std::size_t levels() const { return levels_.size(); }
  /// The finest level's matrix (empty when nothing is built).
  const SparseMatrixR& finest() const;
  /// z = B r: one cycle from a zero guess (a fixed linear operator).
  void apply(const double* r, double* z) const;

 private:
  struct Level {
    SparseMatrixR A, P, R;       // R = P^T, kept to restrict row by row
    std::vector<int> block;      // block b is rows [block[b], block[b + 1])
    std::vector<double> inv_l1;  // 1 / (a_ii + sum of |a_ij| outside i's block)
    // Row i's entries (columns sorted) in A's arrays: [outer_i, lo_i) and
    // [hi_i, outer_{i+1}) lie outside its block, [lo_i, diag_i) is the
    // block's lower part, diag_i the diagonal, (diag_i, hi_i) the upper part.
    std::vector<int> lo, diag, hi;
    mutable Eigen::VectorXd x, b, r, old;
  };
  void cycle(std::size_t l) const;
  std::vector<Level> levels_;
  Eigen::LLT<Eigen::MatrixXd> coarsest_;
};

}  // namespace mps2d
