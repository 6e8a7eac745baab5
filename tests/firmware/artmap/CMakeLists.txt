# Fuzzy ARTMAP: behaviour, agreement with the float reference, and validation on data nobody here
# tuned (circle-in-the-square, Wisconsin breast cancer from python3-sklearn).
ftskill_add_cpputest(test_artmap SOURCES artmap_test.cpp artmap_validation_test.cpp LINK fw_artmap)
target_compile_definitions(test_artmap PRIVATE
  FTSKILL_BREAST_CANCER_CSV="/usr/lib/python3/dist-packages/sklearn/datasets/data/breast_cancer.csv")
# tests/ has no automatic bench area: the host benchmark is added from here.
add_subdirectory(${PROJECT_SOURCE_DIR}/tests/bench/artmap ${CMAKE_BINARY_DIR}/tests/bench/artmap)
