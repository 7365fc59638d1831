# dobcsim::orchestrator — what runs a run: the runner (supervision, admission, the timeline), the launcher of the
# component processes, the recorder, process spawning and the making of a run's PKI. dobcsim-run, dobcsim-sweep and
# dobcsim-pki link it; a user's component never does (it links dobcsim::sdk, which this library links).
add_library(dobcsim_orchestrator STATIC
  src/spawn.cpp
  src/launcher.cpp
  src/recorder.cpp
  src/runner.cpp
  src/supervision.cpp
  src/roster.cpp
  src/admission.cpp
  src/watch.cpp
  src/run_report.cpp
  src/run_files.cpp
  src/make_pki.cpp
  src/record_formats.cpp
  src/link_report.cpp
)
add_library(dobcsim::orchestrator ALIAS dobcsim_orchestrator)
target_include_directories(dobcsim_orchestrator PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(dobcsim_orchestrator PUBLIC dobcsim::sdk PRIVATE dobcsim::formats nlohmann_json::nlohmann_json)
set_target_properties(dobcsim_orchestrator PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME orchestrator)
dobcsim_set_warnings(dobcsim_orchestrator)
if(DOBCSIM_UNITY_BUILD)
  set_target_properties(dobcsim_orchestrator PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)  # top-level CMakeLists.txt
  # Runner::Impl derives from a type of an anonymous namespace: in a unity file that is -Wsubobject-linkage.
  set_source_files_properties(src/runner.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
endif()
target_precompile_headers(dobcsim_orchestrator REUSE_FROM dobcsim_core)  # core's precompiled headers (common/core/CMakeLists.txt)
