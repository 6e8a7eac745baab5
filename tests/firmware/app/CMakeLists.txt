ftskill_add_cpputest(test_app SOURCES application_test.cpp acquisition_rate_test.cpp cell_config_test.cpp save_throttle_test.cpp stored_configuration_test.cpp LINK fw_app)

# The application at the top F/T acquisition rate (8 kHz): the same source compiled with the other
# build setting, and only the rate test run against it.
add_library(fw_app_8k STATIC ${PROJECT_SOURCE_DIR}/firmware/app/application.cpp ${PROJECT_SOURCE_DIR}/firmware/app/board_images.cpp
            ${PROJECT_SOURCE_DIR}/firmware/app/stored_configuration.cpp)
target_include_directories(fw_app_8k PUBLIC ${PROJECT_SOURCE_DIR}/firmware)
target_link_libraries(fw_app_8k PUBLIC fw_core fw_sched fw_nnc fw_ft fw_proto fw_persist fw_config fw_transfer fw_som
                      PRIVATE ftskill_firmware_rules)
target_compile_definitions(fw_app_8k PUBLIC FTSKILL_FT_RATE_HZ=8000)
add_dependencies(fw_app_8k ftskill_build_info)
target_include_directories(fw_app_8k PRIVATE ${FTSKILL_BUILD_INFO_DIR})
ftskill_add_cpputest(test_app_8k SOURCES acquisition_rate_test.cpp LINK fw_app_8k)
