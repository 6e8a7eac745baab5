# The lockstep board (the board side of the lockstep protocol): built for both, the QEMU lockstep
# image and the host's in-process board run it.
add_subdirectory(lockstep_board)
if(FTSKILL_HOST)
  add_subdirectory(linux)
else()
  add_subdirectory(stm32f405)
endif()
