include(GoogleTest)
# Every tests/test_*.cpp is one GoogleTest executable linked against all of
# mps2d.
file(GLOB MPS2D_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${MPS2D_UNIT_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE mps2d::all GTest::gtest GTest::gtest_main mps2d_warnings)
  target_compile_definitions(${name} PRIVATE
    MPS2D_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    MPS2D_REFERENCE_DIR="${PROJECT_SOURCE_DIR}/data/reference"
    MPS2D_BINARY="$<TARGET_FILE:mps2d>")
  add_dependencies(${name} mps2d)
  # Scene validations (whole MPS runs) carry the label "validation"; they are
  # part of the default suite (about 3 minutes on 2 cores) and can be run
  # alone with ctest -L validation, or skipped with ctest -LE validation.
  if(name MATCHES "validation|float")
    set(label validation)
  else()
    set(label unit)
  endif()
  # One OpenMP thread per test: ctest -j2 runs two at once on 2 cores, and
  # oversubscribed OpenMP spins. Tests that need threads set them themselves.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS ${label} TIMEOUT 900 ENVIRONMENT "OMP_NUM_THREADS=1")
endforeach()

# The installed package (docs/extending.md, "Installing mps2d and using it from another
# project"): cmake --install into a fresh prefix, then tests/consumer, a
# project of its own, is configured with find_package(mps2d 0.1), built
# against mps2d::app and mps2d::bodies, and run; it registers a body model
# of its own and runs a scene with it. About a minute (a fresh configure and
# one file to compile). Label install. Not in a sanitizer build, whose
# static libraries would need the consumer built with the same -fsanitize.
if(MPS2D_SANITIZE STREQUAL "")
  add_test(NAME install_consumer
    COMMAND ${CMAKE_COMMAND}
      -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer
      -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer_test
      -DGENERATOR=${CMAKE_GENERATOR} -DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}
      -DCXX_COMPILER=${CMAKE_CXX_COMPILER} -DC_COMPILER=${CMAKE_C_COMPILER}
      -DCXX_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER} -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
  set_tests_properties(install_consumer PROPERTIES LABELS install TIMEOUT 600 ENVIRONMENT "OMP_NUM_THREADS=1")
endif()

# The Python package (python/) installed into a fresh venv as the
# docs/output.md says, its readers checked against the CSV and HDF5 of a tiny run and
# its plots written (tests/test_python_package.sh; about 20 s of CPU, half of
# it making the venv and installing into it). Label python: neither a unit
# test (the sanitizer stage runs -L unit) nor a validation. Skipped (77)
# without Debian's python3-venv, -numpy, -h5py, -matplotlib or -setuptools.
add_test(NAME python_package
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_python_package.sh $<TARGET_FILE:mps2d> ${PROJECT_SOURCE_DIR})
set_tests_properties(python_package PROPERTIES
  LABELS python SKIP_RETURN_CODE 77 TIMEOUT 300 ENVIRONMENT "OMP_NUM_THREADS=1")

# studies/water_arrangement.py (docs/pressure.md) on a
# tiny still-water run, against the start lattice's analytical figures
# (tests/test_water_arrangement.sh; a few seconds). Label python; skipped (77)
# without Debian's python3-numpy, -h5py or -scipy.
add_test(NAME water_arrangement
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_water_arrangement.sh $<TARGET_FILE:mps2d> ${PROJECT_SOURCE_DIR})
set_tests_properties(water_arrangement PROPERTIES
  LABELS python SKIP_RETURN_CODE 77 TIMEOUT 120 ENVIRONMENT "OMP_NUM_THREADS=1")

# The scene-key reference in docs/scenes.md is generated from `mps2d options`
# (scripts/options_reference.py); this fails when the page is out of date.
add_test(NAME docs_options_reference COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/options_reference.py --check --binary $<TARGET_FILE:mps2d> --doc ${PROJECT_SOURCE_DIR}/docs/scenes.md)
set_tests_properties(docs_options_reference PROPERTIES LABELS unit TIMEOUT 60)
# Every relative link of the README and docs/ names a file that exists and,
# with #anchor, a heading of that page (scripts/check_doc_links.py).
add_test(NAME docs_links COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check_doc_links.py ${PROJECT_SOURCE_DIR})
set_tests_properties(docs_links PROPERTIES LABELS unit TIMEOUT 60)

# The XDMF as ParaView reads it, and scripts/render_frames.py, with Debian's
# pvpython (skipped, exit 77, without it): tests/test_paraview.sh. About 10 s
# and 30 s; ctest -L paraview runs just these. Not labelled unit: the
# sanitizer stage (-L unit) need not run ParaView.
foreach(mode readers render)
  add_test(NAME paraview_${mode}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_paraview.sh ${mode} $<TARGET_FILE:mps2d> ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/paraview_${mode})
  set_tests_properties(paraview_${mode} PROPERTIES LABELS paraview SKIP_RETURN_CODE 77 TIMEOUT 300
                       ENVIRONMENT "OMP_NUM_THREADS=1")
endforeach()
