# The dependency rule (DESIGN.md §2) is checked at configure time over the whole tree; these tests
# prove the check refuses a violation and accepts the real tree.
add_test(NAME build.layering.refuses_firmware_including_a_driver
  COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/fixture -P ${PROJECT_SOURCE_DIR}/cmake/check_layering.cmake)
set_tests_properties(build.layering.refuses_firmware_including_a_driver PROPERTIES
  PASS_REGULAR_EXPRESSION "firmware/bad/uses_driver.cpp: #include \"slcan/slcan.hpp\": firmware/ cannot include drivers/ or ports/|dependency rule violated")
add_test(NAME build.layering.source_tree_holds_the_rule
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/check_layering.cmake)
set_tests_properties(build.layering.source_tree_holds_the_rule PROPERTIES PASS_REGULAR_EXPRESSION "dependency rule holds")
