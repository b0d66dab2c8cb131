#pragma once
// Neighbour search by cell-linked lists: O(N) per rebuild. The result is a
// compressed list (CSR) of every pair closer than the search radius, with
// neighbours of each particle in a fixed order, so a run is reproducible.
// The list also keeps each pair's distance at the positions it was built
// from (`dist`): the search computes it anyway, and the operators evaluated
// at those positions in the same step (number density, free surface,
// divergence, the pressure equation's matrix and the gradient, eqs 4-6, 9)
// read it instead of taking a square root per pair again. Operators used
// after particles have moved (the viscous Laplacian of the next predictor,
// collisions, bodies) recompute distances from the current positions: the
// list itself, built with a small skin beyond the largest kernel radius,
// stays valid while particles move by a fraction of l0.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "particles.hpp"

namespace mps2d {

/// The search met a non-finite position (a NaN that reached the positions
/// before the step's health checks): its own type, so that the runner can
/// report the run's failure as the non-finite check, whatever the wording.
struct NonFinitePosition : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct NeighborList {
  double radius = 0.0;
  std::vector<std::size_t> offset;  ///< size N+1; neighbours of i are [offset[i], offset[i+1])
  std::vector<std::uint32_t> index;
  std::vector<double> dist;  ///< |r_j - r_i| of each entry of index, at the positions of the build

  std::size_t begin(std::size_t i) const { return offset[i]; }
  std::size_t end(std::size_t i) const { return offset[i + 1]; }
  std::size_t pairs() const { return index.size(); }
  /// Throws std::logic_error naming `who` when the list has no distances
  /// (one restored from a checkpoint, which keeps only the indices: the step
  /// rebuilds the list before anything reads them).
  void requireDistances(const char* who) const;
};

/// Square cells of side `cell_size` over the particles' bounding box
/// (findNeighbors uses half its radius).
class CellGrid {
 public:
  /// Bins the positions; cells sorted by (row, column), particles within a
  /// cell by index (counting sort: deterministic, serial, O(N)).
  void build(const std::vector<Vec2>& pos, double cell_size);
  /// Cell of a point (clamped into the grid).
  std::size_t cellOf(const Vec2& x) const;
  std::size_t cells() const { return nx_ * ny_; }
  std::size_t nx() const { return nx_; }
  std::size_t ny() const { return ny_; }
  /// Particles of cell c: sorted_[start_[c] .. start_[c+1]).
  const std::vector<std::uint32_t>& sorted() const { return sorted_; }
  const std::vector<std::size_t>& start() const { return start_; }
  /// Positions in the sorted order (a contiguous copy: the search reads these).
  const std::vector<Vec2>& sortedPositions() const { return sorted_pos_; }
  /// Per-thread row buffers of findNeighbors, kept to spare reallocation.
  std::vector<std::vector<std::uint32_t>>& scratch() { return scratch_; }
  std::vector<std::vector<double>>& scratchDistances() { return scratch_dist_; }

 private:
  Vec2 origin_{0, 0};
  double h_ = 1.0;
  std::size_t nx_ = 0, ny_ = 0;
  std::vector<std::size_t> start_;
  std::vector<std::uint32_t> sorted_;
  std::vector<Vec2> sorted_pos_;
  std::vector<std::vector<std::uint32_t>> scratch_;
  std::vector<std::vector<double>> scratch_dist_;
};

/// Every j != i with |r_j - r_i| < radius, for all i (threaded over i).
void findNeighbors(const std::vector<Vec2>& pos, double radius, CellGrid& grid, NeighborList& out);

/// Brute-force O(N^2) reference for tests.
void findNeighborsBruteForce(const std::vector<Vec2>& pos, double radius, NeighborList& out);

/// Order of the fluid tail of `p` by cell (row-major), for Particles::permuteFluid.
std::vector<std::size_t> cellOrderOfFluid(const Particles& p, double cell_size);

}  // namespace mps2d
