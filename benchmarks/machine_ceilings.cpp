#include "benchmarks/machine_ceilings.hpp"

#include <omp.h>

#include <algorithm>
#include <vector>

#include "analysis/pressure_analysis.hpp"

namespace mps2d::bench {

using analysis::median;

double triadBandwidth(std::size_t bytes, int rounds) {
  const std::size_t n = std::max<std::size_t>(1024, bytes / 24);
  std::vector<double> a(n, 1.0), b(n, 2.0), c(n, 0.5);
  // About 0.2 s a round whatever the size (at tens of GB/s).
  const int reps = static_cast<int>(std::max<std::size_t>(3, (std::size_t{4} << 30) / (24 * n)));
  const long N = static_cast<long>(n);
  std::vector<double> gbs;
  for (int r = 0; r < rounds + 1; ++r) {  // round 0 warms the pages and caches
    const double t0 = omp_get_wtime();
#pragma omp parallel
    for (int k = 0; k < reps; ++k) {
#pragma omp for schedule(static)
      for (long i = 0; i < N; ++i) a[static_cast<std::size_t>(i)] = b[static_cast<std::size_t>(i)] + 0.5 * c[static_cast<std::size_t>(i)];
    }
    const double t = omp_get_wtime() - t0;
    if (r > 0) gbs.push_back(24.0 * double(n) * reps / t / 1e9);
    b[static_cast<std::size_t>(r) % n] += a[0] * 1e-300;  // a depends on every round
  }
  return median(gbs);
}

double forkJoinMicroseconds(int regions, int rounds) {
  const int nt = omp_get_max_threads();
  // One write per thread, each to its own cache line.
  std::vector<double> sink(static_cast<std::size_t>(nt) * 16, 0.0), us;
  for (int r = 0; r < rounds; ++r) {
    const double t0 = omp_get_wtime();
    for (int k = 0; k < regions; ++k) {
#pragma omp parallel for schedule(static)
      for (int t = 0; t < nt; ++t) sink[static_cast<std::size_t>(t) * 16] += 1.0;
    }
    us.push_back((omp_get_wtime() - t0) / regions * 1e6);
  }
  return median(us);
}

}  // namespace mps2d::bench
