add_subdirectory(core)
add_subdirectory(runtime)
add_subdirectory(dds)
add_subdirectory(sdk)
