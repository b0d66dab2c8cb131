#include "neighbors.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

namespace mps2d {

void NeighborList::requireDistances(const char* who) const {
  if (dist.size() != index.size())
    throw std::logic_error(std::string(who) + ": the neighbour list holds no pair distances (" +
                           std::to_string(dist.size()) + " for " + std::to_string(index.size()) +
                           " pairs); it must come from findNeighbors at the current positions");
}

void CellGrid::build(const std::vector<Vec2>& pos, double cell_size) {
  h_ = cell_size;
  Vec2 lo(std::numeric_limits<double>::max(), std::numeric_limits<double>::max());
  Vec2 hi = -lo;
  for (const auto& x : pos) {
    // Checked per point: cwiseMin/Max skip a NaN, which would then reach cellOf.
    if (!x.allFinite()) throw NonFinitePosition("neighbour search: non-finite particle position");
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  if (pos.empty()) lo = hi = Vec2::Zero();
  origin_ = lo;
  // A memory bound, not a physics check (escaped particles are caught by the
  // domain box in Simulation): the cell array is refused only when it is both
  // much larger than the point set and large in absolute terms (2^24 cells,
  // 128 MB). The relative test alone refused the hollow frame of a tank's wall
  // particles, whose cells grow as 1/l0^2 while the points grow as 1/l0, from
  // l0 = 0.004 m on in dambreak_large.ini. The budget is checked in double
  // before any conversion: an extent of 1e300 cells does not convert to
  // size_t (undefined behaviour), and the product of two large counts would
  // wrap.
  const double ex = std::floor((hi.x() - lo.x()) / h_) + 1.0, ey = std::floor((hi.y() - lo.y()) / h_) + 1.0;
  const double cells = ex * ey;
  const double relative = 64.0 * static_cast<double>(pos.size()) + 1024.0, absolute = double(std::size_t{1} << 24);
  if (!(cells <= relative || cells <= absolute))  // also refuses NaN (h_ not positive)
  {
    char what[160];
    std::snprintf(what, sizeof what, "%.3g x %.3g cells for %zu points", ex, ey, pos.size());
    throw std::runtime_error(std::string("neighbour search: particles spread over too large a domain (") + what +
                             "; escaped particle?)");
  }
  nx_ = static_cast<std::size_t>(ex);
  ny_ = static_cast<std::size_t>(ey);
  std::vector<std::size_t> cell(pos.size());
  start_.assign(nx_ * ny_ + 1, 0);
  for (std::size_t i = 0; i < pos.size(); ++i) {
    cell[i] = cellOf(pos[i]);
    ++start_[cell[i] + 1];
  }
  std::partial_sum(start_.begin(), start_.end(), start_.begin());
  sorted_.resize(pos.size());
  std::vector<std::size_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < pos.size(); ++i) sorted_[fill[cell[i]]++] = static_cast<std::uint32_t>(i);
  sorted_pos_.resize(pos.size());
  for (std::size_t k = 0; k < pos.size(); ++k) sorted_pos_[k] = pos[sorted_[k]];
}

std::size_t CellGrid::cellOf(const Vec2& x) const {
  // Clamped in double, before the conversion: a point far outside the grid
  // (cellOf is also asked about points that were not binned) would not fit
  // a long. NaN goes to cell 0.
  auto clampCell = [](double f, std::size_t n) -> std::size_t {
    if (!(f > 0.0)) return 0;
    const double last = static_cast<double>(n) - 1.0;
    return f >= last ? n - 1 : static_cast<std::size_t>(f);
  };
  const std::size_t cx = clampCell(std::floor((x.x() - origin_.x()) / h_), nx_);
  const std::size_t cy = clampCell(std::floor((x.y() - origin_.y()) / h_), ny_);
  return cy * nx_ + cx;
}

void findNeighbors(const std::vector<Vec2>& pos, double radius, CellGrid& grid, NeighborList& out) {
  const std::size_t n = pos.size();
  // Cells of half the radius, searched two cells either side: the 5 x 5
  // block covers (2.5 radius)^2 against (3 radius)^2 for 3 x 3 cells of one
  // radius, so 30 % fewer candidates are tested for the same pairs.
  constexpr long span = 2;
  grid.build(pos, radius / span);
  out.radius = radius;
  const double r2max = radius * radius;
  const auto& st = grid.start();
  const auto& so = grid.sorted();
  const auto& sp = grid.sortedPositions();
  const long nx = static_cast<long>(grid.nx()), ny = static_cast<long>(grid.ny());

  // One pass: each thread appends the rows of its own contiguous block of i
  // (static schedule) to its own buffer, then the blocks are copied into
  // place. A row's content depends only on i, so the list is the same at
  // any thread count.
  auto visit = [&](std::size_t i, std::vector<std::uint32_t>& row_out, std::vector<double>& dist_out) {
    const std::size_t c = grid.cellOf(pos[i]);
    const long cx = static_cast<long>(c % grid.nx()), cy = static_cast<long>(c / grid.nx());
    const Vec2 xi = pos[i];
    // The cells of a grid row are consecutive in the sorted order, so each
    // row of the block is one run of the sorted positions.
    const long x0 = std::max(0L, cx - span), x1 = std::min(nx - 1, cx + span);
    for (long yy = std::max(0L, cy - span); yy <= std::min(ny - 1, cy + span); ++yy) {
      const std::size_t k0 = st[static_cast<std::size_t>(yy * nx + x0)], k1 = st[static_cast<std::size_t>(yy * nx + x1) + 1];
      for (std::size_t k = k0; k < k1; ++k) {
        const double d2 = (sp[k] - xi).squaredNorm();
        if (d2 < r2max && so[k] != i) {
          row_out.push_back(so[k]);
          dist_out.push_back(std::sqrt(d2));
        }
      }
    }
  };
  out.offset.assign(n + 1, 0);
  auto& bufs = grid.scratch();
  auto& dbufs = grid.scratchDistances();
  bufs.resize(static_cast<std::size_t>(omp_get_max_threads()));
  dbufs.resize(bufs.size());
  std::vector<std::size_t> first(bufs.size(), n);
#pragma omp parallel
  {
    // The buffers are moved into locals on each thread's own stack for the
    // loop: the vector objects of bufs lie side by side in one cache line,
    // and every push_back writes its vector's end pointer, so appending
    // through bufs[t] itself made the two threads fight over that line
    // (2 threads took twice the CPU of 1 in this loop).
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
    std::vector<std::uint32_t> mine = std::move(bufs[t]);
    std::vector<double> mine_dist = std::move(dbufs[t]);
    mine.clear();
    mine_dist.clear();
    std::size_t my_first = n;
#pragma omp for schedule(static) nowait
    for (std::size_t i = 0; i < n; ++i) {
      if (my_first == n) my_first = i;
      const std::size_t before = mine.size();
      visit(i, mine, mine_dist);
      out.offset[i + 1] = mine.size() - before;
    }
    first[t] = my_first;
    bufs[t] = std::move(mine);
    dbufs[t] = std::move(mine_dist);
  }
  std::partial_sum(out.offset.begin(), out.offset.end(), out.offset.begin());
  out.index.resize(out.offset[n]);
  out.dist.resize(out.offset[n]);
#pragma omp parallel for schedule(static, 1)
  for (std::size_t t = 0; t < bufs.size(); ++t)
    if (first[t] < n) {
      const auto at = static_cast<long>(out.offset[first[t]]);
      std::copy(bufs[t].begin(), bufs[t].end(), out.index.begin() + at);
      std::copy(dbufs[t].begin(), dbufs[t].end(), out.dist.begin() + at);
    }
}

void findNeighborsBruteForce(const std::vector<Vec2>& pos, double radius, NeighborList& out) {
  const std::size_t n = pos.size();
  out.radius = radius;
  out.offset.assign(n + 1, 0);
  out.index.clear();
  out.dist.clear();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const double d = (pos[j] - pos[i]).norm();
      if (d < radius) {
        out.index.push_back(static_cast<std::uint32_t>(j));
        out.dist.push_back(d);
      }
    }
    out.offset[i + 1] = out.index.size();
  }
}

std::vector<std::size_t> cellOrderOfFluid(const Particles& p, double cell_size) {
  std::vector<Vec2> tail(p.pos.begin() + static_cast<long>(p.fluid_begin), p.pos.end());
  CellGrid g;
  g.build(tail, cell_size);
  return std::vector<std::size_t>(g.sorted().begin(), g.sorted().end());
}

}  // namespace mps2d
