# `ftskill board`: images over CAN (the robot's side of the transfer) and the configuration record.
target_link_libraries(ftskill_commands PUBLIC ftskill_board fw_config ftskill_canio)
