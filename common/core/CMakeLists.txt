# dobcsim::core — the numerical core: models, sampled-data simulation, observers, control laws, Riccati,
# scenario loading, recording and metrics. No Fast DDS header is included here.
add_library(dobcsim_core
  src/nonlinear_term.cpp
  src/plant_model.cpp
  src/exosystem.cpp
  src/integrator.cpp
  src/cvode_integrator.cpp
  src/erk_integrator.cpp
  src/sundials_core.cpp
  src/plant_stepper.cpp
  src/disturbance_observer.cpp
  src/full_order_observer.cpp
  src/zoh.cpp
  src/control_law.cpp
  src/riccati.cpp
  src/config_node.cpp
  src/include_path.cpp
  src/readers.cpp
  src/params.cpp
  src/builtin_params.cpp
  src/scenario.cpp
  src/sections_plant.cpp
  src/sections_components.cpp
  src/sections_run.cpp
  src/network_config.cpp
  src/link.cpp
  src/network_report.cpp
  src/metrics.cpp
  src/step_timing.cpp
  src/atomic_file.cpp
  src/reference.cpp
  src/sdp.cpp
  src/lmi.cpp
  src/dobc_design.cpp
  src/linalg.cpp
  src/matrix_exp.cpp
)
add_library(dobcsim::core ALIAS dobcsim_core)
target_include_directories(dobcsim_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(dobcsim_core PUBLIC cxx_std_20)
# CSDP (Debian's libsdp-dev) has no CMake or pkg-config files.
find_path(CSDP_INCLUDE_DIR csdp/declarations.h REQUIRED)
find_library(CSDP_LIBRARY sdp REQUIRED)
find_package(LAPACK REQUIRED)
target_include_directories(dobcsim_core PRIVATE ${CSDP_INCLUDE_DIR})
target_link_libraries(dobcsim_core PRIVATE ${CSDP_LIBRARY} LAPACK::LAPACK)
target_link_libraries(dobcsim_core
  PUBLIC Eigen3::Eigen
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json
  PRIVATE SUNDIALS::cvode_shared SUNDIALS::arkode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunlinsoldense_shared
          SUNDIALS::sunmatrixdense_shared SUNDIALS::sunnonlinsolfixedpoint_shared)
# The include search path's default for an executable of this build tree (no share/ beside it): the source tree's
# scenarios/ (include_path.h, default_scenario_dir). On the one file that uses them, so core is not rebuilt for them.
if(CMAKE_RUNTIME_OUTPUT_DIRECTORY)
  set_source_files_properties(src/include_path.cpp PROPERTIES COMPILE_DEFINITIONS
    "DOBCSIM_BUILD_BIN_DIR=\"${CMAKE_RUNTIME_OUTPUT_DIRECTORY}\";DOBCSIM_SOURCE_SCENARIO_DIR=\"${PROJECT_SOURCE_DIR}/scenarios\"")
endif()
set_target_properties(dobcsim_core PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME core)
dobcsim_set_warnings(dobcsim_core)
if(DOBCSIM_UNITY_BUILD)
  set_target_properties(dobcsim_core PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
  # Their Impl holds types of an anonymous namespace: in a unity file that is -Wsubobject-linkage (and 2-3 s each).
  set_source_files_properties(src/cvode_integrator.cpp src/erk_integrator.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
endif()
# Precompiled headers: the third-party and standard headers nearly every file of core, sdk, formats and orchestrator
# parses, compiled once here and reused by those (REUSE_FROM: the same flags; their extra -D macros appear in none of
# these headers). Not the project's own headers, so that a change to one rebuilds only its includers. Off with
# -DCMAKE_DISABLE_PRECOMPILE_HEADERS=ON. ccache caches PCH builds only with sloppiness pch_defines,time_macros
# (scripts/build.sh sets it); clang stores the headers' mtimes in a PCH and would refuse one ccache restored, hence
# -fno-pch-timestamp.
target_precompile_headers(dobcsim_core PRIVATE
  <Eigen/Core> <algorithm> <chrono> <cmath> <cstdint> <cstdio> <filesystem> <functional> <limits> <map> <memory>
  <mutex> <optional> <sstream> <stdexcept> <string> <string_view> <utility> <vector>)
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  target_compile_options(dobcsim_core PRIVATE "SHELL:-Xclang -fno-pch-timestamp")
endif()
