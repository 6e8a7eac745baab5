# Two-slot flash image: format, newest-valid selection, power cut at every step of a save.
# Record store: every kind at once, compaction, power cut at every step, wear over a long run.
ftskill_add_cpputest(test_persist SOURCES persist_test.cpp record_store_test.cpp
  ${PROJECT_SOURCE_DIR}/tests/doubles/flash_storage_fake.cpp
  LINK fw_persist fw_artmap)
