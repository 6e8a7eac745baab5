# The lockstep board (ports/lockstep_board) and the RAM flash it keeps (platform/ram_flash.hpp).
ftskill_add_cpputest(test_lockstep_board SOURCES lockstep_board_test.cpp ram_flash_test.cpp LINK port_lockstep_board)
