# `ftskill fam` runs the firmware's Fuzzy ARTMAP.
target_link_libraries(ftskill_commands PUBLIC fw_artmap)
