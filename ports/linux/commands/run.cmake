# `ftskill run` runs the whole firmware core: the in-process CAN bus and the file-backed storage.
target_link_libraries(ftskill_commands PUBLIC drv_can_sim drv_file_storage)
