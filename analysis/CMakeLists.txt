# Analysis of what runs write, with no dependency on the solver: roll and
# wave records (fits, phase, period, incident/reflected separation),
# pressure records against an experiment, grid convergence (Richardson, GCI)
# and the stability map's classification of a run's end. Used by the studies,
# the benchmarks and the tests.
add_library(mps2d_analysis roll_analysis.cpp wave_analysis.cpp grid_convergence.cpp pressure_analysis.cpp
                           stability_classify.cpp)
add_library(mps2d::analysis ALIAS mps2d_analysis)
set_target_properties(mps2d_analysis PROPERTIES EXPORT_NAME analysis)
# Included as "analysis/..." (installed under include/mps2d/analysis).
target_include_directories(mps2d_analysis PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/mps2d>)
# core: the run's failure identifiers (FailureCheck) the stability classifier maps.
target_link_libraries(mps2d_analysis PRIVATE Eigen3::Eigen mps2d::core $<BUILD_INTERFACE:mps2d_warnings>)
