# ports/linux/board: the robot's side of an image transfer over CAN (TransferClient), its CAN port,
# the board's identity (read_identity), the image kinds' names and the refusals in words. Used by
# `ftskill board`; host only.
add_library(ftskill_board STATIC transfer_client.cpp can_transfer_port.cpp image_kinds.cpp identity.cpp)
target_include_directories(ftskill_board PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(ftskill_board PUBLIC fw_proto fw_transfer fw_config fw_som platform PRIVATE ftskill_warnings)
