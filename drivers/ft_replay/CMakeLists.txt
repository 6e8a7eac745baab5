# drivers/ft_replay: recorded F/T traces (CSV) as an F/T front end, for `ftskill ft`, `ftskill run`
# and the host tools. Host only. (The pipeline's TOML configuration is ports/linux/ft_config.)
ftskill_driver(ft_replay HOST_ONLY SOURCES ft_replay.cpp DEPENDS fw_ft)
