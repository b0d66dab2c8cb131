# Performance benchmarks. They measure and print and assert nothing, so they
# are not CTest tests (timings on a shared machine are noise, not verdicts).
# Smoke run (a few seconds): bench_fluid --steps 2 --repeats 1 --threads 1 [--ceilings]
add_executable(bench_fluid bench_fluid.cpp machine_ceilings.cpp)
target_link_libraries(bench_fluid PRIVATE mps2d::all mps2d_warnings)
target_compile_definitions(bench_fluid PRIVATE MPS2D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

