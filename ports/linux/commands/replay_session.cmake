# `ftskill replay-session` plays a session into a lockstep board (ports/linux/sim: lockstep_host, session).
target_link_libraries(ftskill_commands PUBLIC ftskill_sim_experiment)
