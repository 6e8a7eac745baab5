ftskill_add_cpputest(test_config
  SOURCES config_test_support.cpp board_config_test.cpp config_image_test.cpp field_text_test.cpp config_doc_test.cpp
  LINK fw_config fw_app drv_bxcan)
# The doc test reads docs/config.md from the source tree.
target_compile_definitions(test_config PRIVATE FTSKILL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
