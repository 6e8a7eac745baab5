# The robot's side of an image transfer (ports/linux/board) against the board's engine
# (firmware/transfer) in-process, over a link that loses, reorders, duplicates or alters frames.
ftskill_add_cpputest(test_board SOURCES transfer_client_test.cpp LINK ftskill_board fw_transfer)
