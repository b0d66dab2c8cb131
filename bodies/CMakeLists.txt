# Floating-body models (seed section 2.7): the passively moving solid of
# Koshizuka & Oka (eqs 18-23) and the equation of motion of Sueyoshi
# (eqs 14-17), with their shared rigid-body geometry, restraints and
# constraints. Picked by name in registry.cpp, the one file that names them
# (other models are added with registerBodyModel).
file(GLOB MPS2D_BODY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(mps2d_bodies ${MPS2D_BODY_SOURCES})
add_library(mps2d::bodies ALIAS mps2d_bodies)
set_target_properties(mps2d_bodies PROPERTIES EXPORT_NAME bodies)
target_link_libraries(mps2d_bodies
  PUBLIC mps2d::core mps2d::config mps2d::integrators
  PRIVATE $<BUILD_INTERFACE:mps2d_warnings>)
