# A user's controller built against the installed dobcsim package (docs/sdk.md), the way anyone outside the
# dobcsim tree would build one:
#   cmake -S examples/saturated_dobc -B build-sat -DCMAKE_PREFIX_PATH=<dobcsim install prefix> && cmake --build build-sat
cmake_minimum_required(VERSION 3.25)
project(saturated_dobc LANGUAGES CXX)

find_package(dobcsim 0.1 CONFIG REQUIRED)

add_executable(saturated-dobc saturated_dobc.cpp)
target_link_libraries(saturated-dobc PRIVATE dobcsim::sdk)
target_compile_features(saturated-dobc PRIVATE cxx_std_20)
target_compile_options(saturated-dobc PRIVATE -Wall -Wextra -Wpedantic)
install(TARGETS saturated-dobc)
