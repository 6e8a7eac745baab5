# Seed 002's contact-formation skills on the board: the SECF set, the classifier (Fuzzy ARTMAP as a
# supervised classifier), the event trigger, the skill graph and its image, the supervisory state
# machine with force limit and guard, and the executor chain a strategy wraps (docs/secf.md).
ftskill_firmware_module(secf SOURCES secf_classifier.cpp event_trigger.cpp skill_image.cpp supervisor.cpp
  DEPENDS core artmap)
