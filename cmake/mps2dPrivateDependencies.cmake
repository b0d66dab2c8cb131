# hypre (BoomerAMG) and SuiteSparse's CHOLMOD, the optional pressure solvers
# of core/linear_solvers.cpp. Neither ships a CMake package on Debian 12, so
# they are found here by file and wrapped as the imported targets
# mps2d_dep::hypre and mps2d_dep::cholmod. The same file runs in mps2d's own
# build and, installed beside mps2dConfig.cmake, in a project that calls
# find_package(mps2d): mps2d_core is a static library by default, and its
# link interface names these targets (LINK_ONLY), so the consumer's link
# needs them too. The exported targets then carry names, not this machine's
# absolute library paths.
#
# Sets mps2d_PRIVATE_DEPENDENCIES_FOUND (TRUE/FALSE) and, when FALSE,
# mps2d_PRIVATE_DEPENDENCIES_MISSING (what was not found).
set(mps2d_PRIVATE_DEPENDENCIES_FOUND TRUE)
set(mps2d_PRIVATE_DEPENDENCIES_MISSING "")

if(NOT TARGET mps2d_dep::hypre)
  find_path(HYPRE_INCLUDE_DIR HYPRE_parcsr_ls.h PATH_SUFFIXES hypre)
  find_library(HYPRE_LIBRARY NAMES HYPRE)
  if(HYPRE_INCLUDE_DIR AND HYPRE_LIBRARY)
    add_library(mps2d_dep::hypre UNKNOWN IMPORTED)
    set_target_properties(mps2d_dep::hypre PROPERTIES
      IMPORTED_LOCATION "${HYPRE_LIBRARY}"
      INTERFACE_INCLUDE_DIRECTORIES "${HYPRE_INCLUDE_DIR}")
  else()
    set(mps2d_PRIVATE_DEPENDENCIES_FOUND FALSE)
    string(APPEND mps2d_PRIVATE_DEPENDENCIES_MISSING " hypre (HYPRE_parcsr_ls.h, libHYPRE; Debian: libhypre-dev)")
  endif()
endif()

if(NOT TARGET mps2d_dep::cholmod)
  find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
  find_library(CHOLMOD_LIBRARY NAMES cholmod)
  if(CHOLMOD_INCLUDE_DIR AND CHOLMOD_LIBRARY)
    add_library(mps2d_dep::cholmod UNKNOWN IMPORTED)
    set_target_properties(mps2d_dep::cholmod PROPERTIES
      IMPORTED_LOCATION "${CHOLMOD_LIBRARY}"
      INTERFACE_INCLUDE_DIRECTORIES "${CHOLMOD_INCLUDE_DIR}")
  else()
    set(mps2d_PRIVATE_DEPENDENCIES_FOUND FALSE)
    string(APPEND mps2d_PRIVATE_DEPENDENCIES_MISSING " CHOLMOD (cholmod.h, libcholmod; Debian: libsuitesparse-dev)")
  endif()
endif()
