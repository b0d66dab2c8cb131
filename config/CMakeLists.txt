# Configuration: how a component declares its scene keys (default, unit,
# description) and how they are read strictly (Boost.Program_options), and
# InputError, the bad-input error that exits 2. The fluid core does not use
# it; integrators, bodies and app do.
add_library(mps2d_config options.cpp)
add_library(mps2d::config ALIAS mps2d_config)
set_target_properties(mps2d_config PROPERTIES EXPORT_NAME config)
target_include_directories(mps2d_config PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/mps2d>)
target_link_libraries(mps2d_config
  PUBLIC Boost::program_options
  PRIVATE $<BUILD_INTERFACE:mps2d_warnings>)
