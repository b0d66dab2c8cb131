# ODE integrators for the floating-body equations of motion: fixed-step
# explicit schemes and CVODE (Adams, BDF) behind one OdeIntegrator interface.
file(GLOB MPS2D_INTEGRATOR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(mps2d_integrators ${MPS2D_INTEGRATOR_SOURCES})
add_library(mps2d::integrators ALIAS mps2d_integrators)
set_target_properties(mps2d_integrators PROPERTIES EXPORT_NAME integrators)
target_link_libraries(mps2d_integrators
  PUBLIC mps2d::core mps2d::config Eigen3::Eigen
         SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
         SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared
  PRIVATE $<BUILD_INTERFACE:mps2d_warnings>)
