# dobcsim::dds — the Fast DDS adapter: DDS endpoint, IDL ⇄ core conversions. The only code that includes
# Fast DDS headers, besides the generated types.
add_library(dobcsim_dds src/dds_endpoint.cpp src/convert.cpp src/pki.cpp)
add_library(dobcsim::dds ALIAS dobcsim_dds)
target_include_directories(dobcsim_dds PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(dobcsim_dds PUBLIC dobcsim::runtime PRIVATE dobcsim::idl)
target_compile_definitions(dobcsim_dds PRIVATE DOBCSIM_SOURCE_SHARE_DIR="${DOBCSIM_SOURCE_SHARE_DIR}"
                                               DOBCSIM_INSTALL_SHARE_DIR="${DOBCSIM_INSTALL_SHARE_DIR}")
set_target_properties(dobcsim_dds PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME dds)
dobcsim_set_warnings(dobcsim_dds)
