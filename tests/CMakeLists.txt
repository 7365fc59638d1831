find_package(GTest REQUIRED)
include(GoogleTest)

# dobcsim_add_gtest(<name> SOURCES ... LIBS ...): one test executable, its cases registered with ctest.
function(dobcsim_add_gtest name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE DOBCSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             DOBCSIM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  dobcsim_set_warnings(${name})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT ${ARG_TIMEOUT} LABELS "${ARG_LABELS}")
endfunction()

dobcsim_add_gtest(core_tests
  SOURCES core/nonlinear_term_test.cpp core/exosystem_test.cpp core/plant_stepper_test.cpp
          core/disturbance_observer_test.cpp core/riccati_test.cpp core/metrics_test.cpp core/design_test.cpp core/full_order_observer_test.cpp
          core/atomic_file_test.cpp
  LIBS dobcsim::core LABELS unit)
dobcsim_add_gtest(config_tests
  SOURCES config/scenario_test.cpp
  LIBS dobcsim::core LABELS unit)
dobcsim_add_gtest(runtime_tests
  SOURCES runtime/closed_loop_test.cpp runtime/protocol_test.cpp runtime/output_loss_test.cpp
  LIBS dobcsim::runtime LABELS integration)

add_executable(dobcsim-inject-nan dds/inject_nan.cpp)
target_link_libraries(dobcsim-inject-nan PRIVATE dobcsim::idl CLI11::CLI11)

dobcsim_add_gtest(system_tests
  SOURCES system/distributed_test.cpp system/scenarios_test.cpp system/swap_test.cpp system/nothing_lost_test.cpp
  LIBS dobcsim::runtime nlohmann_json::nlohmann_json
  LABELS system TIMEOUT 600)
add_dependencies(system_tests dobcsim-run dobcsim-plant dobcsim-disturbance dobcsim-observer dobcsim-controller
                 dobcsim-inject-nan)
