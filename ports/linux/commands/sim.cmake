# `ftskill sim` runs the firmware core against the simulated cell (ports/linux/sim).
target_link_libraries(ftskill_commands PUBLIC ftskill_sim_experiment)
target_link_libraries(ftskill_commands PUBLIC ftskill_kb_json)
