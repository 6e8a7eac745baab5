# The dependency rule (docs/architecture.md) is checked at configure time over the whole tree; these
# tests prove the check refuses a violation and accepts the real tree.
add_test(NAME build.layering.refuses_firmware_including_a_driver
  COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/fixture -P ${PROJECT_SOURCE_DIR}/cmake/check_layering.cmake)
set_tests_properties(build.layering.refuses_firmware_including_a_driver PROPERTIES
  PASS_REGULAR_EXPRESSION "firmware/bad/uses_driver.cpp: #include \"slcan/slcan.hpp\": firmware/ cannot include drivers/ or ports/|dependency rule violated")
add_test(NAME build.layering.source_tree_holds_the_rule
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/check_layering.cmake)
set_tests_properties(build.layering.source_tree_holds_the_rule PROPERTIES PASS_REGULAR_EXPRESSION "dependency rule holds")

# Board-capable drivers (no HOST_ONLY in their ftskill_driver call) are held to firmware's header
# rule; host-only drivers are not. drivers_fixture has one of each, both including <unistd.h> and
# <vector>: only the board-capable one is named. host_driver_fixture has the host-only one alone.
add_test(NAME build.layering.refuses_board_capable_driver_including_heap_or_os_headers
  COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/drivers_fixture -P ${PROJECT_SOURCE_DIR}/cmake/check_layering.cmake)
set_tests_properties(build.layering.refuses_board_capable_driver_including_heap_or_os_headers PROPERTIES
  PASS_REGULAR_EXPRESSION "drivers/heap_user/heap_user.cpp: #include \"vector\": a board-capable driver uses no vendor, OS or heap-using headers"
  FAIL_REGULAR_EXPRESSION "drivers/os_user/")
add_test(NAME build.layering.host_only_driver_may_use_heap_and_os_headers
  COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/host_driver_fixture -P ${PROJECT_SOURCE_DIR}/cmake/check_layering.cmake)
set_tests_properties(build.layering.host_only_driver_may_use_heap_and_os_headers PROPERTIES PASS_REGULAR_EXPRESSION "dependency rule holds")
