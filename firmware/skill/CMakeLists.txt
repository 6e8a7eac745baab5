ftskill_firmware_module(skill
  SOURCES controller.cpp end_condition.cpp knowledge_acquisition.cpp pattern_motion_selection.cpp pretrain.cpp
          primitives.cpp recurrence_guard.cpp rim_search.cpp
  DEPENDS core)
