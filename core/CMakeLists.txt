# The MPS fluid core (seed eqs 1-13). Knows particles, neighbours, operators,
# the pressure equation and the abstract FloatingBody interface; no concrete
# body model or integrator.
file(GLOB MPS2D_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(mps2d_core ${MPS2D_CORE_SOURCES})
add_library(mps2d::core ALIAS mps2d_core)
set_target_properties(mps2d_core PROPERTIES EXPORT_NAME core)
# Headers are included as "core/...", "bodies/...", "mps2d/version.hpp", from
# the source tree here and from include/mps2d when installed.
target_include_directories(mps2d_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/..>
  $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/mps2d>)
# Only linear_solvers.cpp sees hypre, MPI and CHOLMOD; a
# static mps2d_core still passes them to whoever links it (LINK_ONLY in the
# export), which is why the package config finds them again.
target_link_libraries(mps2d_core
  PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX
  PRIVATE $<BUILD_INTERFACE:mps2d_warnings> mps2d_dep::hypre mps2d_dep::cholmod MPI::MPI_CXX)
