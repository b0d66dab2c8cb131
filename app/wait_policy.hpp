#pragma once
// OpenMP threads that wait at a barrier spin by default (GNU libgomp spins
// for a while before it sleeps). mps2d passes through hundreds of parallel
// regions a step (every pass, every CG iteration, every multigrid level), and
// on a shared machine a spinning thread holds its core while its partner
// waits to be scheduled: measured on the large dam break with another job on
// the machine, 2 threads ran 3x slower than 1 with spinning and 0.84x with
// OMP_WAIT_POLICY=passive (docs/benchmarks.md, "Two threads").
//
// libgomp reads its environment once, before main, so the policy cannot be
// changed from inside the process: a program calls this first thing, and
// when the user has set neither OMP_WAIT_POLICY nor GOMP_SPINCOUNT it sets
// OMP_WAIT_POLICY=passive and executes itself again (same arguments). If
// that exec fails the program simply goes on with the default policy.
namespace mps2d {

void preferPassiveOpenMpWaiting(char** argv);

}  // namespace mps2d
