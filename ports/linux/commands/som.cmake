# `ftskill som` trains, labels, evaluates and exports self-organizing maps (ports/linux/som).
target_link_libraries(ftskill_commands PUBLIC ftskill_som)
