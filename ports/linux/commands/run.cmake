# `ftskill run` runs the whole firmware core: CAN through canio (sim, SocketCAN, SLCAN, captures),
# F/T from a quiet source or a replayed trace, storage in a file.
target_link_libraries(ftskill_commands PUBLIC ftskill_canio drv_file_storage drv_ft_replay ftskill_ft_config)
