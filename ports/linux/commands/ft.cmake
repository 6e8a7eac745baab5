# `ftskill ft` runs the F/T pipeline (firmware/ft) over a recorded trace or a Net F/T.
target_link_libraries(ftskill_commands PUBLIC fw_ft drv_ft_replay drv_netft ftskill_ft_config)
