# dobcsim::runtime — messages, the transport interface and the in-memory bus, the component life cycle,
# the four services, the recorder and the runner. Transport-agnostic: no Fast DDS header is included here.
add_library(dobcsim_runtime
  src/messages.cpp
  src/run_id.cpp
  src/inbox.cpp
  src/in_memory_bus.cpp
  src/wiring.cpp
  src/component.cpp
  src/plant_service.cpp
  src/disturbance_service.cpp
  src/observer_service.cpp
  src/controller_service.cpp
  src/controllers.cpp
  src/observers.cpp
  src/plants.cpp
  src/disturbances.cpp
  src/service_factory.cpp
  src/recorder.cpp
  src/spawn.cpp
  src/realtime.cpp
  src/launcher.cpp
  src/runner.cpp
  src/supervision.cpp
)
add_library(dobcsim::runtime ALIAS dobcsim_runtime)
target_include_directories(dobcsim_runtime PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(dobcsim_runtime PUBLIC dobcsim::core Threads::Threads PRIVATE nlohmann_json::nlohmann_json)
set_target_properties(dobcsim_runtime PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME runtime)
dobcsim_set_warnings(dobcsim_runtime)
