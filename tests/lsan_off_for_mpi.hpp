#pragma once
// Include in the one source file of a test executable that runs cg_amg.
//
// Under AddressSanitizer, LeakSanitizer is turned off for that executable
// only: hypre's cg_amg starts MPI, and Open MPI's MPI_Init keeps allocations
// to the process end by design (its plug-ins are unloaded at exit, so the
// stacks cannot even be matched by a suppression). ASan's memory-error
// checks stay on; every other test executable keeps leak detection.
#if defined(__SANITIZE_ADDRESS__)
extern "C" int __lsan_is_turned_off() { return 1; }
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
extern "C" int __lsan_is_turned_off() { return 1; }
#endif
#endif
