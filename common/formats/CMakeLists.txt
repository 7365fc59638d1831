# dobcsim::formats — a finished recording (recording.csv) as MCAP (written here from the MCAP specification;
# zstd/lz4 chunks) and as a MATLAB MAT 5 file (matio; zlib to check the written file). Debian: libzstd-dev,
# liblz4-dev, libmatio-dev (which brings zlib1g-dev).
find_package(PkgConfig REQUIRED)
pkg_check_modules(DOBCSIM_FORMATS_DEPS REQUIRED IMPORTED_TARGET libzstd liblz4 matio zlib)

add_library(dobcsim_formats
  src/recording_csv.cpp
  src/mcap.cpp
  src/mat.cpp
  src/crc32.cpp
  src/text.cpp
)
add_library(dobcsim::formats ALIAS dobcsim_formats)
target_include_directories(dobcsim_formats PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(dobcsim_formats PUBLIC cxx_std_20)
# dobcsim::core for record::PartialFile (atomic outputs); the compression and MAT libraries stay private.
target_link_libraries(dobcsim_formats PUBLIC dobcsim::core PRIVATE PkgConfig::DOBCSIM_FORMATS_DEPS)
set_target_properties(dobcsim_formats PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME formats)
dobcsim_set_warnings(dobcsim_formats)
target_precompile_headers(dobcsim_formats REUSE_FROM dobcsim_core)  # core's precompiled headers (common/core/CMakeLists.txt)
