# The ctest install_consumer (tests/CMakeLists.txt), run as cmake -P:
#   1. cmake --install BUILD_DIR into a fresh WORK/prefix;
#   2. configure tests/consumer (SOURCE) from scratch in WORK/build against
#      it (CMAKE_PREFIX_PATH = WORK/prefix only), with the same generator,
#      compilers, launcher and build type as the mps2d build;
#   3. build it and run it (it checks itself; main.cpp).
# Every step's failure fails the test with the step's output.
foreach(v BUILD_DIR SOURCE WORK GENERATOR CXX_COMPILER C_COMPILER BUILD_TYPE)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "run_consumer_test.cmake: -D${v}= missing")
  endif()
endforeach()

function(step name)
  message(STATUS "==== ${name}: ${ARGN}")
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${name} failed (${rc})")
  endif()
endfunction()

file(REMOVE_RECURSE ${WORK}/prefix ${WORK}/build ${WORK}/out)
step(install ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK}/prefix)
set(args -S ${SOURCE} -B ${WORK}/build -G ${GENERATOR}
    -DCMAKE_PREFIX_PATH=${WORK}/prefix -DCMAKE_BUILD_TYPE=${BUILD_TYPE}
    -DCMAKE_CXX_COMPILER=${CXX_COMPILER} -DCMAKE_C_COMPILER=${C_COMPILER})
if(MAKE_PROGRAM)
  list(APPEND args -DCMAKE_MAKE_PROGRAM=${MAKE_PROGRAM})
endif()
if(CXX_LAUNCHER)
  list(APPEND args -DCMAKE_CXX_COMPILER_LAUNCHER=${CXX_LAUNCHER})
endif()
step(configure ${CMAKE_COMMAND} ${args})
step(build ${CMAKE_COMMAND} --build ${WORK}/build)
step(run ${WORK}/build/consumer ${WORK}/out)
