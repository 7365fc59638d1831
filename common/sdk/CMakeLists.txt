# dobcsim::sdk — the component world, everything a component executable links (docs/sdk.md): the role interfaces
# (include/dobcsim/sdk: controller, observer, plant, disturbance, params, main), the component life cycle and the
# transport interface (include/dobcsim/runtime), the in-memory bus, the four services and the built-in laws,
# observers, plant and exosystem (include/dobcsim/services), and the whole main of a component (arguments, scenario,
# the DDS endpoint in the run's partition, signals, exit codes). Users' components link it and nothing else.
# src/dds is the Fast DDS adapter (endpoint, IDL ⇄ core conversions, the security files a participant loads): the
# only code here that includes Fast DDS headers, besides the generated types.
# What runs a run (runner, launcher, recorder, spawn, the PKI's making) is the orchestrator (common/orchestrator),
# which links this library; this one never links it.
add_library(dobcsim_sdk STATIC
  src/messages.cpp
  src/run_id.cpp
  src/inbox.cpp
  src/in_memory_bus.cpp
  src/wiring.cpp
  src/lifecycle.cpp
  src/component.cpp
  src/controller_ownership.cpp
  src/plant_service.cpp
  src/timed_link.cpp
  src/disturbance_service.cpp
  src/observer_service.cpp
  src/controller_service.cpp
  src/controllers.cpp
  src/observers.cpp
  src/plants.cpp
  src/fmu_plant.cpp
  src/fmu_law.cpp
  src/disturbances.cpp
  src/service_factory.cpp
  src/realtime.cpp
  src/component_main.cpp
  src/stop_signals.cpp
  src/dds/dds_endpoint.cpp
  src/dds/convert.cpp
  src/dds/pki.cpp
)
add_library(dobcsim::sdk ALIAS dobcsim_sdk)
target_include_directories(dobcsim_sdk PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(dobcsim_sdk PUBLIC dobcsim::core Threads::Threads
                                  PRIVATE dobcsim::fmi dobcsim::idl CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(dobcsim_sdk PRIVATE DOBCSIM_SOURCE_SHARE_DIR="${DOBCSIM_SOURCE_SHARE_DIR}"
                                               DOBCSIM_INSTALL_SHARE_DIR="${DOBCSIM_INSTALL_SHARE_DIR}")
set_target_properties(dobcsim_sdk PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME sdk)
dobcsim_set_warnings(dobcsim_sdk)
if(DOBCSIM_UNITY_BUILD)
  set_target_properties(dobcsim_sdk PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)  # top-level CMakeLists.txt
endif()
target_precompile_headers(dobcsim_sdk REUSE_FROM dobcsim_core)  # core's precompiled headers (common/core/CMakeLists.txt)
