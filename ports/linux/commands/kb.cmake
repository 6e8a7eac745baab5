# `ftskill kb` reads and writes the firmware's knowledge-base images.
target_link_libraries(ftskill_commands PUBLIC fw_kb)
target_link_libraries(ftskill_commands PUBLIC ftskill_kb_json)
