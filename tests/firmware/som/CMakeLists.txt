# The self-organizing map: lattice, tables, monitoring, bounded training, range edges, and
# agreement with a double-precision SOM written from the SOM_PAK manual (som_reference.hpp), and
# the board image (refusals, round trip).
ftskill_add_cpputest(test_som SOURCES som_test.cpp som_reference_test.cpp som_image_test.cpp som_monitor_test.cpp
                     som_timing_test.cpp LINK fw_som)
