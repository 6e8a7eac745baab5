# `ftskill can`: frame encode/decode, demo capture, SLCAN adapter on a pty.
target_link_libraries(ftskill_commands PUBLIC ftskill_canio)
target_link_libraries(ftskill_commands PUBLIC ftskill_capture)
