# A user's disturbance source built against the installed dobcsim package (docs/sdk.md):
#   cmake -S examples/gust -B build-gust -DCMAKE_PREFIX_PATH=<dobcsim install prefix> && cmake --build build-gust
cmake_minimum_required(VERSION 3.25)
project(gust LANGUAGES CXX)

find_package(dobcsim 0.1 CONFIG REQUIRED)

add_executable(gust gust.cpp)
target_link_libraries(gust PRIVATE dobcsim::sdk)
target_compile_features(gust PRIVATE cxx_std_20)
target_compile_options(gust PRIVATE -Wall -Wextra -Wpedantic)
install(TARGETS gust)
