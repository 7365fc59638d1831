find_package(GTest REQUIRED)
include(GoogleTest)

# dobcsim_add_gtest(<name> SOURCES ... LIBS ...): one test executable, its cases registered with ctest.
function(dobcsim_add_gtest name)
  cmake_parse_arguments(ARG "SERIAL" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE DOBCSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             DOBCSIM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  dobcsim_set_warnings(${name})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  set(serial)
  if(ARG_SERIAL)
    set(serial RUN_SERIAL TRUE)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT ${ARG_TIMEOUT} LABELS "${ARG_LABELS}" ${serial})
endfunction()

dobcsim_add_gtest(core_tests
  SOURCES core/nonlinear_term_test.cpp core/exosystem_test.cpp core/plant_stepper_test.cpp
          core/disturbance_observer_test.cpp core/riccati_test.cpp core/metrics_test.cpp core/design_test.cpp core/full_order_observer_test.cpp
          core/atomic_file_test.cpp core/link_test.cpp core/step_timing_test.cpp
  LIBS dobcsim::core nlohmann_json::nlohmann_json LABELS unit)
dobcsim_add_gtest(config_tests
  SOURCES config/scenario_test.cpp config/include_path_test.cpp config/params_test.cpp
  LIBS dobcsim::core LABELS unit)
dobcsim_add_gtest(runtime_tests
  SOURCES runtime/closed_loop_test.cpp runtime/protocol_test.cpp runtime/output_loss_test.cpp runtime/network_test.cpp
          runtime/supervision_test.cpp runtime/spawn_test.cpp runtime/supervision_machine_test.cpp runtime/dispatch_test.cpp
          runtime/runner_parts_test.cpp runtime/lifecycle_hooks_test.cpp
  LIBS dobcsim::orchestrator nlohmann_json::nlohmann_json LABELS integration)

if(TARGET dobcsim-alloc-counter)
  dobcsim_add_gtest(alloc_tests
    SOURCES core/allocation_test.cpp
    LIBS dobcsim::orchestrator dobcsim-alloc-counter LABELS unit)
endif()

dobcsim_add_gtest(sdk_unit_tests
  SOURCES sdk/stop_signals_test.cpp sdk/exit_codes_test.cpp sdk/convert_test.cpp sdk/lifecycle_test.cpp
          sdk/controller_ownership_test.cpp
  LIBS dobcsim::sdk dobcsim::idl LABELS unit)
# convert_test.cpp tests the SDK's one IDL ↔ core conversion per message (common/sdk/src/dds/convert.h, private).
target_include_directories(sdk_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/common/sdk/src)

dobcsim_add_gtest(sweep_tests
  SOURCES sweep/spec_test.cpp
  LIBS dobcsim::sweep LABELS unit)
dobcsim_add_gtest(sweep_run_tests
  SOURCES sweep/sweep_run_test.cpp
  LIBS dobcsim::orchestrator LABELS system TIMEOUT 600)
add_dependencies(sweep_run_tests dobcsim-sweep dobcsim-run dobcsim-plant dobcsim-disturbance dobcsim-observer
                 dobcsim-controller)

# A sweep on a single-node Slurm cluster started by the test (scripts/slurm-cluster.sh; root, slurm-wlm, munge).
add_test(NAME sweep.slurm COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep/slurm_test.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
                                  ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/slurm-test)
set_tests_properties(sweep.slurm PROPERTIES LABELS system TIMEOUT 600 SKIP_RETURN_CODE 77)

add_executable(dobcsim-rogue dds/rogue.cpp)
target_link_libraries(dobcsim-rogue PRIVATE dobcsim::idl CLI11::CLI11)

# The heap count over Fast DDS runs the services under valgrind, which cannot run sanitized binaries: native only.
set(dobcsim_valgrind_tests system/allocation_test.cpp)
if(DOBCSIM_SANITIZE)
  set(dobcsim_valgrind_tests)
endif()
dobcsim_add_gtest(system_tests
  SOURCES system/distributed_test.cpp system/scenarios_test.cpp system/swap_test.cpp system/isolation_test.cpp
          system/nothing_lost_test.cpp system/timing_test.cpp ${dobcsim_valgrind_tests}
  LIBS dobcsim::orchestrator nlohmann_json::nlohmann_json
  LABELS system TIMEOUT 600)
# The network model paced by the wall clock, over Fast DDS, at h = 10 ms: the links' delays (5.5-7.5 ms round the
# loop) stay below h, so the paced loop keeps its delay margin through a scheduling stall of the machine. (At h = 1 ms
# they exceeded it, and beside other tests on 2 cores the A4D loop diverged: CI, 2026-12-21.)
dobcsim_add_gtest(realtime_tests
  SOURCES system/realtime_network_test.cpp
  LIBS dobcsim::orchestrator nlohmann_json::nlohmann_json
  LABELS system TIMEOUT 600)
# DDS Security runs alone: under CPU load from other tests a secure loop has been seen to stall (a plant output that
# neither the reliable protocol nor the components' re-sends brought to the observer for 10 s; Fast DDS 2.9's secure
# path, cause not found: docs/security.md). Alone, it has not stalled. Under stress-ng it stalled once in 87 secure runs
# (2026-12-21, with the rogue participants of Security.ASecureRun…): not gone, so RUN_SERIAL stays.
add_executable(security_tests system/security_test.cpp)
target_link_libraries(security_tests PRIVATE dobcsim::orchestrator nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
target_compile_definitions(security_tests PRIVATE DOBCSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" DOBCSIM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
dobcsim_set_warnings(security_tests)
# Security.ThreeSecureRunsAtOnceBesideStressNg… (three secure runs at once beside stress-ng on both cores, twice:
# 47-72 s) needs RUN_SERIAL in any case, as the load tests do. Once the others may run in parallel, discover it
# apart (TEST_FILTER) to keep it alone.
gtest_discover_tests(security_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS system RUN_SERIAL TRUE)
add_dependencies(security_tests dobcsim-run dobcsim-plant dobcsim-disturbance dobcsim-observer dobcsim-controller
                 dobcsim-rogue dobcsim-pki)
add_dependencies(realtime_tests dobcsim-run dobcsim-plant dobcsim-disturbance dobcsim-observer dobcsim-controller)
add_dependencies(system_tests dobcsim-run dobcsim-plant dobcsim-disturbance dobcsim-observer dobcsim-controller dobcsim-design
                 dobcsim-rogue dobcsim-pki)

# Determinism under full CPU load (stress-ng): alone, so the load disturbs no other test's timing.
add_executable(load_tests system/load_test.cpp)
target_link_libraries(load_tests PRIVATE dobcsim::orchestrator nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
target_compile_definitions(load_tests PRIVATE DOBCSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" DOBCSIM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
dobcsim_set_warnings(load_tests)
gtest_discover_tests(load_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 LABELS system RUN_SERIAL TRUE)
add_dependencies(load_tests dobcsim-run dobcsim-plant dobcsim-disturbance dobcsim-observer dobcsim-controller)

# Four components in four network namespaces (root; tc netem), via a discovery server: docs/hosts.md.
add_test(NAME system.netns COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/system/netns_test.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
                                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/netns-test)
set_tests_properties(system.netns PROPERTIES LABELS system TIMEOUT 600 SKIP_RETURN_CODE 77)

# The topic types must be standard IDL 4 (no fastddsgen-only leniency such as case-sensitive names): another
# vendor's compiler (Eclipse Cyclone DDS's idlc, Debian's cyclonedds-tools) must accept idl/dobcsim.idl.
find_program(DOBCSIM_IDLC idlc)
if(DOBCSIM_IDLC)
  add_test(NAME idl.accepted_by_cyclonedds_idlc
           COMMAND ${CMAKE_COMMAND} -E chdir ${CMAKE_CURRENT_BINARY_DIR} ${DOBCSIM_IDLC} ${DOBCSIM_IDL})
  set_tests_properties(idl.accepted_by_cyclonedds_idlc PROPERTIES LABELS unit)
else()
  message(STATUS "idlc (cyclonedds-tools) not found: the IDL conformance test is not built")
endif()

# The SDK as a user gets it: install this build to a staging prefix, build examples/ against that package as
# out-of-tree projects (find_package(dobcsim CONFIG)), then run them in the distributed loop (sdk_tests), and run
# the installed executables themselves on scenarios copied out of the tree (sdk/installed_test.cpp). Label
# system-sdk: -L system selects them with the system tests, -L sdk alone (the image's test stage in CI runs the
# layers and these: scripts/ci-containers.sh).
set(DOBCSIM_STAGE ${PROJECT_BINARY_DIR}/sdk-stage)
set(DOBCSIM_EXAMPLES_BIN ${PROJECT_BINARY_DIR}/examples)
add_test(NAME sdk.install COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${DOBCSIM_STAGE})
set_tests_properties(sdk.install PROPERTIES FIXTURES_SETUP sdk_stage LABELS system-sdk)
foreach(example saturated_dobc eso dc_motor gust fmu_plant)
  add_test(NAME sdk.example.${example}.build
           COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR}/examples/${example} -DBINARY=${DOBCSIM_EXAMPLES_BIN}/${example}
                   -DPREFIX=${DOBCSIM_STAGE} -DGENERATOR=${CMAKE_GENERATOR} -DCXX=${CMAKE_CXX_COMPILER}
                   -DSANITIZE=${DOBCSIM_SANITIZE} -P ${CMAKE_CURRENT_SOURCE_DIR}/sdk/build_example.cmake)
  set_tests_properties(sdk.example.${example}.build PROPERTIES FIXTURES_REQUIRED sdk_stage FIXTURES_SETUP sdk_examples
                       LABELS system-sdk TIMEOUT 600)
endforeach()
add_executable(sdk_tests sdk/saturated_dobc_test.cpp sdk/eso_test.cpp sdk/dc_motor_test.cpp sdk/gust_test.cpp sdk/python_law_test.cpp sdk/python_observer_test.cpp
                         sdk/installed_test.cpp sdk/fmu_plant_example_test.cpp)
target_link_libraries(sdk_tests PRIVATE dobcsim::orchestrator nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
target_compile_definitions(sdk_tests PRIVATE DOBCSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" DOBCSIM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
                                             DOBCSIM_EXAMPLES_BIN="${DOBCSIM_EXAMPLES_BIN}" DOBCSIM_STAGE="${DOBCSIM_STAGE}")
dobcsim_set_warnings(sdk_tests)
gtest_discover_tests(sdk_tests DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 600 LABELS system-sdk FIXTURES_REQUIRED sdk_examples)
add_dependencies(sdk_tests dobcsim-run dobcsim-plant dobcsim-disturbance dobcsim-observer dobcsim-controller)
if(TARGET dobcsim-py-controller)
  add_dependencies(sdk_tests dobcsim-py-controller dobcsim-py-observer)
endif()

# FMI: the loader against FMUs the tests build from C sources (tests/fmi/fmus); recording formats against
# independent readers (node's @mcap/core, scipy.io.loadmat).
add_subdirectory(fmi)
add_subdirectory(formats)

# The figures README.md, docs/sweeps.md, docs/networked.md and docs/benchmarks.md (its counts) quote, against the runs that give them
# (scripts/doc-figures; the 1,000-run uncertainty table is left to `scripts/doc-figures sweeps-uncertainty`).
add_test(NAME docs.figures COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/doc-figures --check
         --bin ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} readme sweeps-frequency networked-delay benchmarks-counts)
set_tests_properties(docs.figures PROPERTIES LABELS system TIMEOUT 600)

# Long runs (issue 27 item 4): over a 100,000-step A4D DOBC run the runner's and every component's resident memory
# and open file descriptors stay flat — at the end at most 1.1 × their figure at a fifth of the run + 4 MiB (+ 4
# descriptors) — in one process and over Fast DDS (bench/long_run.sh; a TERM stops the run it started). Label slow
# only: scripts/test.sh and .ci/run run it with the rest, `ctest -LE slow` leaves it out. Native only: under a
# sanitizer the memory is the sanitizer's (AddressSanitizer holds freed memory in its quarantine).
if(NOT DOBCSIM_SANITIZE)
  add_test(NAME long_run.in_process
           COMMAND bash ${PROJECT_SOURCE_DIR}/bench/long_run.sh 100000 --in-process --bin ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
  add_test(NAME long_run.distributed  # DDS domain 228: no other test's
           COMMAND bash ${PROJECT_SOURCE_DIR}/bench/long_run.sh 100000 --domain 228 --bin ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
  set_tests_properties(long_run.in_process long_run.distributed PROPERTIES LABELS slow TIMEOUT 300)
endif()

# Chaos, seeded (issue 27 item 5; docs/chaos.md): scripts/chaos kills (SIGKILL), stops (SIGSTOP) and continues
# (SIGCONT) components and starts impostors (a second component under a member's name, dobcsim-rogue) at seeded
# simulation steps of standby runs with a timeline, and checks that every verdict is the one its model predicts
# (a named failure or a standby's takeover, never "ok" when it is not, never a hang), that no acknowledged row is
# lost, that nothing is left running or in /dev/shm, and that the same seed gives the same verdicts twice. Bounded:
# seed 222 gives 8 faults of 5 kinds over three 20 s runs, run twice (about 1 min on 2 cores). chaos.checks_can_fail
# sabotages one short run's cleanup and passes only if the orphan, lost-row and shm checks catch it. DDS domains
# 201 and 202 (200-204 are the chaos script's; 200 is its default for runs by hand).
add_test(NAME chaos.seeded
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/chaos --bin ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
                 --seed 222 --rate 0.3 --duration 20 --runs 3 --repeat 2 --domain 201)
add_test(NAME chaos.checks_can_fail
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/chaos --bin ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} --self-test
                 --domain 202)
set_tests_properties(chaos.seeded chaos.checks_can_fail PROPERTIES LABELS "system;chaos" TIMEOUT 300)
