# The paper's DOBC as an FMU (docs/fmi.md, "The paper's DOBC as an FMU").
#
# dobcsim-dobc-fmu: the FMU's binary, dobcsim_dobc.so, one for every scenario (the scenario's numbers are in the
# FMU's resources/dobc.txt). dobcsim's own observer (13) and law (7) are compiled into it, so it computes what the
# built-in ones compute; only the fmi2* functions are exported (a version script). The FMI 2.0 declarations are
# the project's own, written from the standard (tests/fmi/fmus/include/fmi2_decl.h). Not instrumented by
# DOBCSIM_SANITIZE: an FMU goes into other tools' processes.
set(dobc_fmu_src ${CMAKE_CURRENT_SOURCE_DIR})
set(dobc_fmu_dir ${CMAKE_BINARY_DIR}/fmu-export)
set(dobc_fmu_so ${dobc_fmu_dir}/dobcsim_dobc.so)
set(core_src ${PROJECT_SOURCE_DIR}/common/core/src)
add_library(dobcsim-dobc-fmu MODULE
  dobc_fmu.cpp
  ${core_src}/nonlinear_term.cpp ${core_src}/plant_model.cpp ${core_src}/zoh.cpp
  ${core_src}/disturbance_observer.cpp ${core_src}/control_law.cpp ${core_src}/matrix_exp.cpp)
set_target_properties(dobcsim-dobc-fmu PROPERTIES
  PREFIX "" OUTPUT_NAME dobcsim_dobc LIBRARY_OUTPUT_DIRECTORY ${dobc_fmu_dir}
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  COMPILE_OPTIONS "" LINK_OPTIONS "")
target_compile_features(dobcsim-dobc-fmu PRIVATE cxx_std_20)
target_include_directories(dobcsim-dobc-fmu PRIVATE ${dobc_fmu_src} ${PROJECT_SOURCE_DIR}/common/core/include
                                                    ${PROJECT_SOURCE_DIR}/tests/fmi/fmus/include)
target_link_libraries(dobcsim-dobc-fmu PRIVATE Eigen3::Eigen m)
target_link_options(dobcsim-dobc-fmu PRIVATE -Wl,--version-script=${dobc_fmu_src}/dobc_fmu.map -Wl,-z,defs -s)
set_property(TARGET dobcsim-dobc-fmu APPEND PROPERTY LINK_DEPENDS ${dobc_fmu_src}/dobc_fmu.map)

find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)

# dobcsim-fmu-export: writes a scenario's FMU; the binary above is embedded in it (.incbin), so the tool is whole
# wherever it is installed.
add_executable(dobcsim-fmu-export main.cpp)
target_link_libraries(dobcsim-fmu-export PRIVATE dobcsim::core CLI11::CLI11 PkgConfig::LIBZIP)
target_include_directories(dobcsim-fmu-export PRIVATE ${dobc_fmu_src})
target_compile_definitions(dobcsim-fmu-export PRIVATE DOBCSIM_DOBC_FMU_SO="${dobc_fmu_so}")
set_source_files_properties(main.cpp PROPERTIES OBJECT_DEPENDS ${dobc_fmu_so})
add_dependencies(dobcsim-fmu-export dobcsim-dobc-fmu)
dobcsim_set_warnings(dobcsim-fmu-export)
install(TARGETS dobcsim-fmu-export RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
