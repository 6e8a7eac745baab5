# Seed 002's contact-formation skills on the board (firmware/secf): the classifier (answers,
# unclassified, full, image), the event trigger, the skill graph's checks and image refusals, the
# supervisory state machine (paths, outside-graph reactions, force limit and guard, timeouts).
ftskill_add_cpputest(test_secf SOURCES secf_classifier_test.cpp event_trigger_test.cpp skill_image_test.cpp
  supervisor_test.cpp LINK fw_secf)
