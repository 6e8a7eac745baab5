ftskill_add_cpputest(test_canio SOURCES canio_test.cpp LINK ftskill_canio ftskill_capture)
target_compile_definitions(test_canio PRIVATE FTSKILL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# tests/CMakeLists.txt walks only firmware/drivers/ports/build: the CAN interop tests, the fuzz
# targets and the CAN host benchmark are added from here (guarded: another folder may add them).
foreach(dir interop/can fuzz bench/can)
  if(EXISTS ${PROJECT_SOURCE_DIR}/tests/${dir}/CMakeLists.txt)
    string(REPLACE "/" "_" marker ${dir})
    get_property(done GLOBAL PROPERTY FTSKILL_ADDED_${marker})
    if(NOT done)
      set_property(GLOBAL PROPERTY FTSKILL_ADDED_${marker} TRUE)
      add_subdirectory(${PROJECT_SOURCE_DIR}/tests/${dir} ${CMAKE_BINARY_DIR}/tests/${dir})
    endif()
  endif()
endforeach()
