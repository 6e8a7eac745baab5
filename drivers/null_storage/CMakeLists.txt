# Storage of a board without non-volatile memory: every access refused (the QEMU smoke image).
# Header-only, board-capable.
ftskill_driver(null_storage)
