# The executables: four services and the runner. Each main is thin; the logic lives in the libraries (the services'
# mains are dobcsim::sdk's, the same a user's component uses).

foreach(svc plant disturbance observer controller)
  add_executable(dobcsim-${svc} ${svc}/main.cpp)
  target_link_libraries(dobcsim-${svc} PRIVATE dobcsim::sdk)
  dobcsim_set_warnings(dobcsim-${svc})
  install(TARGETS dobcsim-${svc} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endforeach()

add_executable(dobcsim-run runner/main.cpp)
target_link_libraries(dobcsim-run PRIVATE dobcsim::orchestrator CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(dobcsim-run PRIVATE DOBCSIM_SOURCE_SHARE_DIR="${DOBCSIM_SOURCE_SHARE_DIR}")
dobcsim_set_warnings(dobcsim-run)
install(TARGETS dobcsim-run RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The plotting script sits beside the executables in the build tree too, so the runner finds it the same way.
configure_file(${PROJECT_SOURCE_DIR}/scripts/dobcsim-plot ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/dobcsim-plot COPYONLY)

add_executable(dobcsim-pki pki/main.cpp)
target_link_libraries(dobcsim-pki PRIVATE dobcsim::orchestrator CLI11::CLI11)
dobcsim_set_warnings(dobcsim-pki)
install(TARGETS dobcsim-pki RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

add_executable(dobcsim-sweep sweep/main.cpp)
target_link_libraries(dobcsim-sweep PRIVATE dobcsim::sweep CLI11::CLI11)
dobcsim_set_warnings(dobcsim-sweep)
install(TARGETS dobcsim-sweep RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

add_executable(dobcsim-reference reference/main.cpp)
target_link_libraries(dobcsim-reference PRIVATE dobcsim::core CLI11::CLI11 nlohmann_json::nlohmann_json)
dobcsim_set_warnings(dobcsim-reference)
install(TARGETS dobcsim-reference RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

add_executable(dobcsim-design design/main.cpp)
target_link_libraries(dobcsim-design PRIVATE dobcsim::core CLI11::CLI11)
dobcsim_set_warnings(dobcsim-design)
install(TARGETS dobcsim-design RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# dobcsim-fmu-export and the DOBC FMU's binary it embeds (docs/fmi.md, "The paper's DOBC as an FMU").
add_subdirectory(fmu_export)

# Python control laws (pybind11, embedded interpreter): `component: python:LAW.py`. Built when pybind11 and the
# Python headers are there (scripts/install-deps.sh installs them). Debian's interpreter, so its numpy is found.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG QUIET)
if(pybind11_FOUND)
  add_library(dobcsim_python STATIC py_controller/python_common.cpp py_controller/python_law.cpp py_controller/python_observer.cpp)
  target_include_directories(dobcsim_python PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/py_controller)
  target_link_libraries(dobcsim_python PUBLIC dobcsim::sdk pybind11::embed)
  dobcsim_set_warnings(dobcsim_python)
  add_executable(dobcsim-py-controller py_controller/main.cpp)
  target_link_libraries(dobcsim-py-controller PRIVATE dobcsim::sdk dobcsim_python)
  dobcsim_set_warnings(dobcsim-py-controller)
  add_executable(dobcsim-py-observer py_observer/main.cpp)
  target_link_libraries(dobcsim-py-observer PRIVATE dobcsim::sdk dobcsim_python)
  dobcsim_set_warnings(dobcsim-py-observer)
  install(TARGETS dobcsim-py-controller dobcsim-py-observer RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
else()
  message(STATUS "pybind11 not found: dobcsim-py-controller (Python control laws) is not built")
endif()
