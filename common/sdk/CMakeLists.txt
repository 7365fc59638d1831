# dobcsim::sdk — what a component executable links: the whole main of a component (arguments, scenario, DDS
# endpoint in the run's partition, service, signals, exit codes). Users' controllers link it too (docs/sdk.md).
add_library(dobcsim_sdk STATIC src/component_main.cpp src/stop_signals.cpp)
add_library(dobcsim::sdk ALIAS dobcsim_sdk)
target_include_directories(dobcsim_sdk PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(dobcsim_sdk PUBLIC dobcsim::runtime dobcsim::dds PRIVATE CLI11::CLI11)
set_target_properties(dobcsim_sdk PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME sdk)
dobcsim_set_warnings(dobcsim_sdk)
