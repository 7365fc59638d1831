# A plant from another tool, as an FMU, under the paper's DOBC (docs/fmi.md): this builds motor.fmu (FMI 2.0 Model
# Exchange, a DC motor in C) and puts the scenarios beside it; the installed dobcsim-run runs them.
#   cmake -S examples/fmu_plant -B build-fmu && cmake --build build-fmu
#   dobcsim-run build-fmu/motor_fmu_dobc.yaml build-fmu/motor_fmu_sf.yaml --out fmu-out
# Only a C compiler is needed: an FMU includes nothing of dobcsim's.
cmake_minimum_required(VERSION 3.25)
project(fmu_plant LANGUAGES C)

# The binary, named after the modelIdentifier, with its FMI functions the only symbols it exports.
add_library(motor MODULE motor.c)
set_target_properties(motor PROPERTIES PREFIX "" C_VISIBILITY_PRESET hidden C_STANDARD 11
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/fmu/binaries/linux64)
target_compile_options(motor PRIVATE -Wall -Wextra)

# The FMU: a zip of modelDescription.xml and binaries/linux64/motor.so (FMI 2.0, section 2.4).
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/motor.fmu
                   COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/modelDescription.xml fmu/modelDescription.xml
                   COMMAND ${CMAKE_COMMAND} -E chdir fmu ${CMAKE_COMMAND} -E tar cf ../motor.fmu --format=zip modelDescription.xml binaries
                   DEPENDS motor ${CMAKE_CURRENT_SOURCE_DIR}/modelDescription.xml
                   WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                   COMMENT "Packing motor.fmu")
add_custom_target(motor_fmu ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/motor.fmu)
foreach(s motor_fmu.yaml motor_fmu_dobc.yaml motor_fmu_sf.yaml)
  configure_file(scenarios/${s} ${CMAKE_CURRENT_BINARY_DIR}/${s} COPYONLY)
endforeach()
