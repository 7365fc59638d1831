cmake_minimum_required(VERSION 3.25)
project(dobcsim VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Distributed simulation of disturbance-observer-based control over Fast DDS")

# Tests, benchmarks and the sample scenarios are built only when dobcsim is the top-level project.
string(COMPARE EQUAL "${CMAKE_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}" DOBCSIM_IS_TOP_LEVEL)
option(DOBCSIM_BUILD_TESTS "Build dobcsim's tests" ${DOBCSIM_IS_TOP_LEVEL})
option(DOBCSIM_BUILD_BENCH "Build dobcsim's benchmarks" ${DOBCSIM_IS_TOP_LEVEL})
option(DOBCSIM_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(DOBCSIM_UNITY_BUILD "Compile the libraries core, sdk and orchestrator in unity batches of 8 files: a cold build \
needs much less CPU (shared templates instantiated once a batch), an edit recompiles its whole batch" OFF)
option(DOBCSIM_FUZZ "Build the fuzz targets (clang: libFuzzer, ASan, UBSan on everything; scripts/fuzz.sh)" OFF)
set(DOBCSIM_SANITIZE "" CACHE STRING
    "Sanitizers for every target: address,undefined or thread (scripts/sanitize.sh); empty: none")
if(DOBCSIM_SANITIZE)
  if(DOBCSIM_FUZZ AND NOT DOBCSIM_SANITIZE STREQUAL "address,undefined")
    message(FATAL_ERROR "DOBCSIM_FUZZ goes with DOBCSIM_SANITIZE=address,undefined only (libFuzzer needs ASan)")
  endif()
  if(NOT DOBCSIM_SANITIZE MATCHES "^(address,undefined|thread)$")
    message(FATAL_ERROR "DOBCSIM_SANITIZE='${DOBCSIM_SANITIZE}': expected address,undefined or thread")
  endif()
  add_compile_options(-fsanitize=${DOBCSIM_SANITIZE} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${DOBCSIM_SANITIZE})
  if(DOBCSIM_SANITIZE MATCHES "undefined")
    add_compile_options(-fno-sanitize-recover=undefined)
  endif()
endif()
if(DOBCSIM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "DOBCSIM_FUZZ needs clang (libFuzzer): configure with CMAKE_CXX_COMPILER=clang++")
  endif()
  if(DOBCSIM_SANITIZE)  # ASan and UBSan come from DOBCSIM_SANITIZE: one tree for the tests and the fuzz target
    add_compile_options(-fsanitize=fuzzer-no-link)
  else()
    add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
    add_link_options(-fsanitize=address,undefined)
  endif()
endif()

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
if(DOBCSIM_IS_TOP_LEVEL)
  # All executables in one folder, so the runner finds the services beside itself.
  set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endif()
include(DobcsimWarnings)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS 6 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(Threads REQUIRED)

# Where executables look for their data (QoS profiles, plot scripts) when run from the build tree;
# installed executables look in ../share/dobcsim relative to themselves first.
set(DOBCSIM_SOURCE_SHARE_DIR "${PROJECT_SOURCE_DIR}")
set(DOBCSIM_INSTALL_SHARE_DIR "${CMAKE_INSTALL_FULL_DATADIR}/dobcsim")

add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(services)

install(DIRECTORY config/ DESTINATION ${CMAKE_INSTALL_DATADIR}/dobcsim/config)
include(DobcsimPackage)
install(DIRECTORY scenarios/ DESTINATION ${CMAKE_INSTALL_DATADIR}/dobcsim/scenarios)
install(PROGRAMS scripts/dobcsim-plot DESTINATION ${CMAKE_INSTALL_BINDIR})
# Install component "extras", files no build step reads (the image copies them after its compile: docker/Dockerfile):
# the examples, sources and scenarios, whose scenarios include a4d/*.yaml from the installed scenarios above, found
# by the executables relative to themselves (docs/scenarios.md, "Includes and the search path"); and
# scripts/networked-study.sh as bin/dobcsim-networked-study, which installed runs the dobcsim-sweep beside it on
# share/dobcsim/scenarios/networked and builds nothing.
install(DIRECTORY examples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/dobcsim/examples COMPONENT extras)
install(PROGRAMS scripts/networked-study.sh DESTINATION ${CMAKE_INSTALL_BINDIR} RENAME dobcsim-networked-study
        COMPONENT extras)

# Counts a process's heap allocations (tests/support/alloc_counter.cpp): linked by the allocation tests and the core
# benchmark. Not under sanitizers, which replace malloc themselves.
if((DOBCSIM_BUILD_TESTS OR DOBCSIM_BUILD_BENCH) AND NOT DOBCSIM_SANITIZE)
  add_library(dobcsim-alloc-counter STATIC tests/support/alloc_counter.cpp)
  target_include_directories(dobcsim-alloc-counter INTERFACE ${PROJECT_SOURCE_DIR}/tests/support)
  dobcsim_set_warnings(dobcsim-alloc-counter)
endif()
if(DOBCSIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DOBCSIM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(DOBCSIM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
