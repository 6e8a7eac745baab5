# The board side of the lockstep protocol (drivers/lockstep): one loop, built into the QEMU
# lockstep image (ports/stm32f405) and into the host's in-process board (ports/linux/sim). It
# composes drivers with the Application, so it is port code, not a firmware module; it follows the
# firmware rules because it runs on the board.
add_library(port_lockstep_board STATIC lockstep_board.cpp)
target_include_directories(port_lockstep_board PUBLIC ${PROJECT_SOURCE_DIR}/ports)
target_link_libraries(port_lockstep_board PUBLIC fw_app drv_lockstep drv_slcan platform PRIVATE ftskill_firmware_rules)
