# Scene files and the run loop (they name concrete components, so they live
# here and not in core/), and the mps2d command line.
add_library(mps2d_app scene.cpp flume_scene.cpp runner.cpp run_checkpoint.cpp wait_policy.cpp)
target_link_libraries(mps2d_app PUBLIC mps2d_core mps2d_integrators mps2d_bodies PRIVATE mps2d_warnings)

# mps2d_all: everything a program or test links against.
add_library(mps2d_all INTERFACE)
target_link_libraries(mps2d_all INTERFACE mps2d_app mps2d_core mps2d_integrators mps2d_bodies mps2d_analysis)

add_executable(mps2d main.cpp)
target_link_libraries(mps2d PRIVATE mps2d_all mps2d_warnings)
