ftskill_firmware_module(app SOURCES application.cpp board_images.cpp cell_config.cpp stored_configuration.cpp DEPENDS core sched nnc ft proto persist config transfer som)
# F/T acquisition rate of the application: 1 kHz default, up to 8 kHz.
set(FTSKILL_FT_RATE_HZ 1000 CACHE STRING "F/T acquisition rate in Hz: 1000, 2000, 4000 or 8000")
set_property(CACHE FTSKILL_FT_RATE_HZ PROPERTY STRINGS 1000 2000 4000 8000)
target_compile_definitions(fw_app PUBLIC FTSKILL_FT_RATE_HZ=${FTSKILL_FT_RATE_HZ})
# The version and commit FT_IDENTITY reports (build_info.hpp, regenerated at every build, rewritten
# only when the commit changes).
set(FTSKILL_BUILD_INFO_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated CACHE INTERNAL "build_info.hpp folder")
add_custom_target(ftskill_build_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${FTSKILL_BUILD_INFO_DIR}/build_info.hpp
          -DVERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/build_info.cmake
  BYPRODUCTS ${FTSKILL_BUILD_INFO_DIR}/build_info.hpp
  COMMENT "build_info.hpp")
add_dependencies(fw_app ftskill_build_info)
target_include_directories(fw_app PRIVATE ${FTSKILL_BUILD_INFO_DIR})
