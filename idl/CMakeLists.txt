# Topic types, generated from dobcsim.idl by fastddsgen at build time (never committed).
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(DOBCSIM_IDL ${CMAKE_CURRENT_SOURCE_DIR}/dobcsim.idl CACHE INTERNAL "the topic types")
set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/generated/dobcsim/msg)
set(gen_files ${gen_dir}/dobcsim.cxx ${gen_dir}/dobcsim.h ${gen_dir}/dobcsimPubSubTypes.cxx ${gen_dir}/dobcsimPubSubTypes.h)
add_custom_command(
  OUTPUT ${gen_files}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}
  COMMAND ${FASTDDSGEN} -replace -d ${gen_dir} ${DOBCSIM_IDL}
  DEPENDS ${DOBCSIM_IDL}
  COMMENT "fastddsgen: generating the topic types from dobcsim.idl"
  VERBATIM)

add_library(dobcsim_idl STATIC ${gen_files})
add_library(dobcsim::idl ALIAS dobcsim_idl)
target_include_directories(dobcsim_idl PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>)
target_link_libraries(dobcsim_idl PUBLIC fastrtps fastcdr)
target_compile_features(dobcsim_idl PUBLIC cxx_std_20)
set_target_properties(dobcsim_idl PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME idl)
install(FILES ${DOBCSIM_IDL} DESTINATION ${CMAKE_INSTALL_DATADIR}/dobcsim/idl)
