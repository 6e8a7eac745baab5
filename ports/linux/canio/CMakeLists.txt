# Host CAN I/O: --can parsing and opening (SocketCAN, SLCAN over a tty/pty, the simulation bus),
# pty serial ports, capture writers (candump log, pcap 227). Used by the ftskill subcommands.
add_library(ftskill_canio STATIC canio.cpp serial.cpp capture.cpp message_fields.cpp demo.cpp)
target_include_directories(ftskill_canio PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(ftskill_canio PUBLIC ftskill_host drv_socketcan drv_slcan drv_can_sim fw_proto ftskill_robot util)
