# The scenario loader's fuzz target (clang's libFuzzer; scripts/fuzz.sh configures a separate build with
# -DDOBCSIM_FUZZ=ON, which instruments everything with ASan and UBSan and builds only what the target needs).
add_executable(dobcsim-fuzz-scenario scenario_fuzzer.cpp)
target_link_libraries(dobcsim-fuzz-scenario PRIVATE dobcsim::core)
target_link_options(dobcsim-fuzz-scenario PRIVATE -fsanitize=fuzzer)
dobcsim_set_warnings(dobcsim-fuzz-scenario)
