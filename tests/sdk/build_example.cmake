# Configures and builds one example against the staged install, with the compiler that built the package (and its
# sanitizer, if any: scripts/sanitize.sh), as a user would:
#   cmake -DSOURCE= -DBINARY= -DPREFIX= -DGENERATOR= -DCXX= [-DSANITIZE=address,undefined|thread] -P this
file(REMOVE_RECURSE ${BINARY})
set(extra)
if(SANITIZE)
  list(APPEND extra -DCMAKE_CXX_FLAGS=-fsanitize=${SANITIZE} -DCMAKE_EXE_LINKER_FLAGS=-fsanitize=${SANITIZE})
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE} -B ${BINARY} -G ${GENERATOR} -DCMAKE_PREFIX_PATH=${PREFIX}
                        -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=${CXX} ${extra}
                RESULT_VARIABLE configured)
if(NOT configured EQUAL 0)
  message(FATAL_ERROR "configuring ${SOURCE} against ${PREFIX} failed")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${BINARY} RESULT_VARIABLE built)
if(NOT built EQUAL 0)
  message(FATAL_ERROR "building ${SOURCE} failed")
endif()
