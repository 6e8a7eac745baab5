ftskill_add_cpputest(test_skill
  SOURCES controller_test.cpp end_condition_test.cpp knowledge_acquisition_test.cpp measurement_window_test.cpp
          outbox_test.cpp pattern_motion_selection_test.cpp pretrain_test.cpp primitives_test.cpp
          recurrence_guard_test.cpp rim_search_test.cpp
  LINK fw_skill)
