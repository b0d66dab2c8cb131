cmake_minimum_required(VERSION 3.25)
# C is enabled as well as C++: FindHDF5 probes the C compiler wrapper.
project(mps2d VERSION 0.1.0 LANGUAGES C CXX)

# A user who forgets -DCMAKE_BUILD_TYPE must still get an optimised solver.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# The libraries are static by default (-DBUILD_SHARED_LIBS=ON for shared
# ones); installed programs then find shared ones in ../lib.
include(GNUInstallDirs)
if(BUILD_SHARED_LIBS)
  set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
endif()

# The tests (GoogleTest) are built unless -DBUILD_TESTING=OFF; GoogleTest is
# looked for only then.
option(BUILD_TESTING "build the tests (needs GoogleTest)" ON)

# Minimum versions, here and in the installed mps2dConfig.cmake.
set(MPS2D_EIGEN3_VERSION 3.4)
set(MPS2D_OPENMP_VERSION 4.5)  # GCC 12 reports OpenMP 4.5; ask for nothing newer.
set(MPS2D_BOOST_VERSION 1.74)
set(MPS2D_HDF5_VERSION 1.10)
set(MPS2D_SUNDIALS_VERSION 6.4)
find_package(Eigen3 ${MPS2D_EIGEN3_VERSION} REQUIRED NO_MODULE)
find_package(OpenMP ${MPS2D_OPENMP_VERSION} REQUIRED COMPONENTS CXX)
find_package(Boost ${MPS2D_BOOST_VERSION} REQUIRED COMPONENTS program_options)
find_package(HDF5 ${MPS2D_HDF5_VERSION} REQUIRED COMPONENTS C CXX)
find_package(SUNDIALS ${MPS2D_SUNDIALS_VERSION} REQUIRED)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
endif()
# The pressure solve's optional solvers (core/linear_solvers): hypre's BoomerAMG
# (Debian's libhypre-dev is built with MPI and needs its C++ bindings) and
# SuiteSparse's CHOLMOD, as the imported targets mps2d_dep::hypre and
# mps2d_dep::cholmod (the file is installed with the package).
find_package(MPI REQUIRED COMPONENTS C CXX)
include(cmake/mps2dPrivateDependencies.cmake)
if(NOT mps2d_PRIVATE_DEPENDENCIES_FOUND)
  message(FATAL_ERROR "not found:${mps2d_PRIVATE_DEPENDENCIES_MISSING}")
endif()

# Sanitizers and fuzzing (docs/validation.md, "Sanitizers and fuzzing").
#   -DMPS2D_SANITIZE=address,undefined  every target built with -fsanitize=LIST
#       -fno-omit-frame-pointer; undefined behaviour aborts (no recovery) so a
#       finding fails its test. GCC or Clang.
#   -DMPS2D_FUZZ=ON  (Clang only) builds the libFuzzer targets of fuzz/ and
#       registers their short run in ctest (label fuzz); everything else is
#       built with -fsanitize=fuzzer-no-link plus MPS2D_SANITIZE (default
#       address,undefined). The tests and benchmarks are not built there:
#       the ordinary and the sanitizer builds cover them.
set(MPS2D_SANITIZE "" CACHE STRING "comma-separated -fsanitize= list for every target (e.g. address,undefined); empty: none")
option(MPS2D_FUZZ "build the libFuzzer targets in fuzz/ (needs CC=clang CXX=clang++)" OFF)
if(MPS2D_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MPS2D_FUZZ=ON needs Clang (libFuzzer): configure with CC=clang CXX=clang++")
  endif()
  if(MPS2D_SANITIZE STREQUAL "")
    set(MPS2D_SANITIZE "address,undefined" CACHE STRING "" FORCE)
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(NOT MPS2D_SANITIZE STREQUAL "")
  # _GLIBCXX_ASSERTIONS: bounds checks in the standard containers, which
  # ASan misses when an index stays within a vector's capacity.
  add_compile_options(-fsanitize=${MPS2D_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_compile_definitions(_GLIBCXX_ASSERTIONS)
  add_link_options(-fsanitize=${MPS2D_SANITIZE})
endif()

add_library(mps2d_warnings INTERFACE)
target_compile_options(mps2d_warnings INTERFACE -Wall -Wextra -Wpedantic)

configure_file(core/version.hpp.in ${CMAKE_BINARY_DIR}/generated/mps2d/version.hpp @ONLY)

if(BUILD_TESTING)
  enable_testing()
endif()
add_subdirectory(config)
add_subdirectory(core)
add_subdirectory(integrators)
add_subdirectory(waves)
add_subdirectory(output)
add_subdirectory(bodies)
add_subdirectory(analysis)
add_subdirectory(app)
if(MPS2D_FUZZ)
  add_subdirectory(fuzz)
else()
  if(BUILD_TESTING)
    add_subdirectory(tests)
  endif()
  add_subdirectory(studies)
  add_subdirectory(benchmarks)
endif()

# ---- cmake --install: programs, libraries, headers, scripts, scenes and
# the CMake package (find_package(mps2d); cmake/mps2dConfig.cmake.in).
# Not in a fuzz build, whose benchmarks are not built.
if(NOT MPS2D_FUZZ)
  set(MPS2D_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/mps2d)
  set(MPS2D_INSTALL_SCRIPTSDIR ${CMAKE_INSTALL_DATADIR}/mps2d/scripts)
  set(MPS2D_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/mps2d/data)
  set(MPS2D_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/mps2d)
  install(TARGETS mps2d_config mps2d_core mps2d_integrators mps2d_waves mps2d_output mps2d_bodies mps2d_app mps2d_analysis mps2d_all
                  mps2d bench_fluid compare_bodies flume_sweep
          EXPORT mps2dTargets
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  # The headers keep the source tree's layout, so that #include "core/..."
  # works the same in-tree and against an installed mps2d (the targets'
  # INSTALL_INTERFACE include directory is include/mps2d).
  foreach(dir config core integrators waves output bodies app analysis studies benchmarks)
    install(DIRECTORY ${dir}/ DESTINATION ${MPS2D_INSTALL_INCLUDEDIR}/${dir} FILES_MATCHING PATTERN "*.hpp")
  endforeach()
  install(FILES ${CMAKE_BINARY_DIR}/generated/mps2d/version.hpp DESTINATION ${MPS2D_INSTALL_INCLUDEDIR}/mps2d)
  file(GLOB MPS2D_SCRIPTS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scripts/*.py ${PROJECT_SOURCE_DIR}/studies/*.py
                                          ${PROJECT_SOURCE_DIR}/benchmarks/*.py)
  install(PROGRAMS ${MPS2D_SCRIPTS} DESTINATION ${MPS2D_INSTALL_SCRIPTSDIR})
  install(DIRECTORY data/ DESTINATION ${MPS2D_INSTALL_DATADIR})
  # The Python package's source (pip install PREFIX/share/mps2d/python).
  install(DIRECTORY python/ DESTINATION ${CMAKE_INSTALL_DATADIR}/mps2d/python
          PATTERN "__pycache__" EXCLUDE PATTERN "*.egg-info" EXCLUDE)
  install(EXPORT mps2dTargets NAMESPACE mps2d:: DESTINATION ${MPS2D_INSTALL_CMAKEDIR})
  include(CMakePackageConfigHelpers)
  configure_package_config_file(cmake/mps2dConfig.cmake.in ${CMAKE_BINARY_DIR}/mps2dConfig.cmake
    INSTALL_DESTINATION ${MPS2D_INSTALL_CMAKEDIR}
    PATH_VARS MPS2D_INSTALL_INCLUDEDIR MPS2D_INSTALL_SCRIPTSDIR MPS2D_INSTALL_DATADIR)
  # 0.x: a minor version may break the interface, so 0.1 accepts 0.1.*.
  write_basic_package_version_file(${CMAKE_BINARY_DIR}/mps2dConfigVersion.cmake
    VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
  install(FILES ${CMAKE_BINARY_DIR}/mps2dConfig.cmake ${CMAKE_BINARY_DIR}/mps2dConfigVersion.cmake
                cmake/mps2dPrivateDependencies.cmake
          DESTINATION ${MPS2D_INSTALL_CMAKEDIR})
endif()
