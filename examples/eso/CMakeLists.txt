# A user's observer built against the installed dobcsim package (docs/sdk.md):
#   cmake -S examples/eso -B build-eso -DCMAKE_PREFIX_PATH=<dobcsim install prefix> && cmake --build build-eso
cmake_minimum_required(VERSION 3.25)
project(eso LANGUAGES CXX)

find_package(dobcsim 0.1 CONFIG REQUIRED)

add_executable(linear-eso linear_eso.cpp)
target_link_libraries(linear-eso PRIVATE dobcsim::sdk)
target_compile_features(linear-eso PRIVATE cxx_std_20)
target_compile_options(linear-eso PRIVATE -Wall -Wextra -Wpedantic)
install(TARGETS linear-eso)
