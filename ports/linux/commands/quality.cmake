# `ftskill quality` runs the firmware's quality evaluator (seed 004).
target_link_libraries(ftskill_commands PUBLIC fw_quality)
