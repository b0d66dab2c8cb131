# Wave making and absorbing (seed section 3.2): linear and second-order
# Stokes wave theory, the piston wavemaker (a KinematicDriver of the core)
# and the damping-zone absorber (a PostCorrectionForcing of the core). The
# fluid core names none of them; app/flume_scene.cpp builds them from a scene.
file(GLOB MPS2D_WAVE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(mps2d_waves ${MPS2D_WAVE_SOURCES})
add_library(mps2d::waves ALIAS mps2d_waves)
set_target_properties(mps2d_waves PROPERTIES EXPORT_NAME waves)
target_link_libraries(mps2d_waves
  PUBLIC mps2d::core
  PRIVATE $<BUILD_INTERFACE:mps2d_warnings>)
