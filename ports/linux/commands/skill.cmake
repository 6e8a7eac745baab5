# `ftskill skill` learns, inspects and exports seed 002's contact-formation skills (ports/linux/skill).
target_link_libraries(ftskill_commands PUBLIC ftskill_skill)
