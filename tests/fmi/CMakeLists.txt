add_subdirectory(fmus)

# The FMU loader (common/fmi) against hand-written descriptions, zips written by the tests (limits, traversal,
# not-a-zip) and the test FMUs built from C sources in fmus/ into ${CMAKE_BINARY_DIR}/fmus.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)
dobcsim_add_gtest(fmi_tests
  SOURCES model_description_test.cpp archive_test.cpp fmu_test.cpp
  LIBS dobcsim::fmi PkgConfig::LIBZIP
  LABELS unit TIMEOUT 300)
target_compile_definitions(fmi_tests PRIVATE DOBCSIM_TEST_FMU_DIR="${CMAKE_BINARY_DIR}/fmus")
if(TARGET dobcsim-test-fmus)
  add_dependencies(fmi_tests dobcsim-test-fmus)
endif()

# FMUs as the plant of whole runs (in one process and over Fast DDS): label system.
dobcsim_add_gtest(fmu_plant_tests
  SOURCES fmu_plant_test.cpp
  LIBS dobcsim::orchestrator nlohmann_json::nlohmann_json
  LABELS system TIMEOUT 600)
target_compile_definitions(fmu_plant_tests PRIVATE DOBCSIM_TEST_FMU_DIR="${CMAKE_BINARY_DIR}/fmus")
add_dependencies(fmu_plant_tests dobcsim-run dobcsim-plant dobcsim-disturbance dobcsim-observer dobcsim-controller)
if(TARGET dobcsim-test-fmus)
  add_dependencies(fmu_plant_tests dobcsim-test-fmus)
endif()

# Everything else with an FMU plant (docs/fmi.md, "What runs"): reruns, one process = four, live swap, standby
# failover, timelines, a sweep of an FMU parameter, network links, real time. DDS domains 183, 185–189, 197.
dobcsim_add_gtest(fmu_system_tests
  SOURCES fmu_system_test.cpp
  LIBS dobcsim::orchestrator nlohmann_json::nlohmann_json
  LABELS system TIMEOUT 600)
target_compile_definitions(fmu_system_tests PRIVATE DOBCSIM_TEST_FMU_DIR="${CMAKE_BINARY_DIR}/fmus")
add_dependencies(fmu_system_tests dobcsim-run dobcsim-sweep dobcsim-plant dobcsim-disturbance dobcsim-observer dobcsim-controller)
if(TARGET dobcsim-test-fmus)
  add_dependencies(fmu_system_tests dobcsim-test-fmus)
endif()

# The other direction: the paper's DOBC exported as an FMU (dobcsim-fmu-export) and loaded back as the law
# (law: fmu): byte-identical to the built-in DOBC, in one process and over Fast DDS (docs/fmi.md). DDS domain 230.
dobcsim_add_gtest(fmu_export_tests
  SOURCES fmu_export_test.cpp
  LIBS dobcsim::fmi dobcsim::orchestrator
  LABELS system TIMEOUT 600)
add_dependencies(fmu_export_tests dobcsim-fmu-export dobcsim-run dobcsim-plant dobcsim-disturbance dobcsim-observer
                 dobcsim-controller)
