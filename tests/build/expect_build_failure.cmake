# Builds TARGET in BUILD_DIR and passes only if the build fails with output matching EXPECT
# (cmake -P). Proves that a rule of the build (no heap, the dependency rule) really bites.
execute_process(COMMAND ${CMAKE_COMMAND} --build ${BUILD_DIR} --target ${TARGET}
  OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
if(rc EQUAL 0)
  message(FATAL_ERROR "${TARGET} built, but the build must refuse it")
endif()
if(NOT "${out}${err}" MATCHES "${EXPECT}")
  message(FATAL_ERROR "${TARGET} failed, but not for the expected reason (${EXPECT}):\n${out}${err}")
endif()
message(STATUS "${TARGET} refused as expected")
