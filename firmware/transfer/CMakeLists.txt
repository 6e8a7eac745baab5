# The board's side of an image transfer over CAN (transfer.hpp; docs/can-protocol.md, "Images over
# CAN (v2)"): segments, acknowledgements, refusals, reads with flow control, the list.
ftskill_firmware_module(transfer SOURCES transfer.cpp DEPENDS core proto)
