# `ftskill classify` runs the firmware's fuzzy classifier.
target_link_libraries(ftskill_commands PUBLIC fw_fuzzy)
