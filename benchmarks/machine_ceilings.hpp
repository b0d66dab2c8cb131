#pragma once
// What the machine itself allows, measured beside the solver (bench_fluid
// --ceilings), so that the pressure solve's time and its 2-thread speed-up
// can be set against a ceiling measured in the same run, not quoted from a
// data sheet (how far the solve is from one sparse
// matrix-vector product per unknown per iteration at memory bandwidth).
//
// All figures are medians over a few rounds at the caller's current OpenMP
// thread count; they are printed, never asserted (timings on a shared
// machine are noise, not verdicts).
#include <cstddef>

namespace mps2d::bench {

/// Bandwidth [GB/s] of the triad a = b + s c over three arrays of `bytes` in
/// all (24 bytes counted per element: two reads and one write), repeated
/// inside one parallel region so that the fork is not what is timed.
double triadBandwidth(std::size_t bytes, int rounds = 5);

/// The cost [us] of one empty `#pragma omp parallel for` over the team, i.e.
/// of waking the team and joining it, under the process's wait policy
/// (app/wait_policy: passive unless the user set one).
double forkJoinMicroseconds(int regions = 20000, int rounds = 3);

}  // namespace mps2d::bench
