# A user's plant built against the installed dobcsim package (docs/sdk.md):
#   cmake -S examples/dc_motor -B build-motor -DCMAKE_PREFIX_PATH=<dobcsim install prefix> && cmake --build build-motor
cmake_minimum_required(VERSION 3.25)
project(dc_motor LANGUAGES CXX)

find_package(dobcsim 0.1 CONFIG REQUIRED)

add_executable(dc-motor dc_motor.cpp)
target_link_libraries(dc-motor PRIVATE dobcsim::sdk)
target_compile_features(dc-motor PRIVATE cxx_std_20)
target_compile_options(dc-motor PRIVATE -Wall -Wextra -Wpedantic)
install(TARGETS dc-motor)
