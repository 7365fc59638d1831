# dobcsim::sweep — sweep files, their cases, the local and Slurm executors and the results table. No Fast DDS
# header: each run is a dobcsim-run process.
add_library(dobcsim_sweep
  src/spec.cpp
  src/expression.cpp
  src/case_file.cpp
  src/results.cpp
  src/local_executor.cpp
  src/gather.cpp
  src/slurm.cpp
)
add_library(dobcsim::sweep ALIAS dobcsim_sweep)
target_include_directories(dobcsim_sweep PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(dobcsim_sweep PUBLIC dobcsim::core dobcsim::orchestrator PRIVATE yaml-cpp nlohmann_json::nlohmann_json)
set_target_properties(dobcsim_sweep PROPERTIES EXPORT_NAME sweep)
dobcsim_set_warnings(dobcsim_sweep)
