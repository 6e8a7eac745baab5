# The host end of the lockstep link (ports/linux/sim/lockstep_host, session): `ftskill sim --target`
# and `--record`, `ftskill replay-session`. The QEMU side of the same tests is in tests/target
# (board.qemu.replay_equivalence, board.qemu.sim_target_qemu_completes_a_table_two_insertion).
set(ls_out ${CMAKE_CURRENT_BINARY_DIR})
file(WRITE ${ls_out}/centred.csv "dx_mm,dy_mm,drz_deg\n0,0,0\n")
file(WRITE ${ls_out}/first.csv "dx_mm,dy_mm,drz_deg\n0.7,0.8,0.8\n")
file(WRITE ${ls_out}/bad.session "# not a session\nK08\nQ123\n")
file(WRITE ${ls_out}/plus_first.session "# + before any @\n+\n@00000000000007D0\nX\n")
file(WRITE ${ls_out}/flash_bad_crc.session "# CRC-32 of 01020304 is B63CFBCD\nF000000000000000400000000\nf01020304\nK08\nX\n")
file(WRITE ${ls_out}/flash_after_cell.session "# flash after K\nK08\nF0000000000000004B63CFBCD\nf01020304\nX\n")
file(WRITE ${ls_out}/flash_short.session "# 8 bytes announced, 4 sent\nF0000000000000008B63CFBCD\nf01020304\nK08\nX\n")
file(WRITE ${ls_out}/short_sample_first.session "# g before any G\ng000000000000000000000000\n@00000000000003E8\nX\n")

ftskill_cli_test(sim.bad_target_names_the_option RC nonzero ARGS sim --target fpga --offsets ${ls_out}/centred.csv
  OUT "--target")
ftskill_cli_test(sim.target_qemu_without_image_says_which RC 3
  ARGS sim --target qemu:/nonexistent/board.elf --offsets ${ls_out}/centred.csv --quiet
  OUT "no board image /nonexistent/board.elf")
ftskill_cli_test(sim.record_unwritable_path_fails RC 4
  ARGS sim --offsets ${ls_out}/centred.csv --record /nonexistent/dir/s.txt --quiet OUT "cannot write /nonexistent/dir/s.txt")
ftskill_cli_test(sim.target_host_completes_a_table_two_insertion RC 0
  ARGS sim --target host --kb acq --offsets ${ls_out}/first.csv --quiet
  OUT "board: host over the lockstep link.*summary: success 1/1")
ftskill_cli_test(sim.collision_stops_with_overload RC 0
  ARGS sim --offsets ${ls_out}/centred.csv --collision 2 --quiet OUT "collision 2.0 mm: stop overload")
# A malformed session is refused before any board runs, naming the file and line (exit 3).
function(replay_refusal name session expect)
  ftskill_cli_test(replay_session.${name} RC 3
    ARGS replay-session ${ls_out}/${session} --target host --frames ${ls_out}/${session}.frames OUT "${expect}")
endfunction()
replay_refusal(malformed_session_names_the_line bad.session "bad.session:3: unknown record")
replay_refusal(plus_tick_before_any_tick_names_the_line plus_first.session "plus_first.session:2: a [+] tick before the first @ tick")
replay_refusal(flash_with_a_wrong_crc_names_the_line flash_bad_crc.session "flash_bad_crc.session:3: the flash transfer's CRC-32 differs")
replay_refusal(flash_after_the_cell_record_names_the_line flash_after_cell.session "flash_after_cell.session:3: flash after the K line")
replay_refusal(flash_short_of_its_length_names_the_line flash_short.session "flash_short.session:4: the flash transfer above ends short of its length")
replay_refusal(short_sample_before_any_long_one_names_the_line short_sample_first.session "short_sample_first.session:2: a g sample before the first G sample")

# A session recorded from the built-in board, replayed into the host build behind the lockstep
# link: the same frames, byte for byte, as the recording board sent; the same session with the long
# records only (a file from before g and +) too.
add_test(NAME cli.replay_session.host_build_sends_the_recorded_frames
  COMMAND ${CMAKE_COMMAND} -DFTSKILL=$<TARGET_FILE:ftskill> -DWORK=${ls_out}/host_replay -DPYTHON=/usr/bin/python3
          -DLONG_SESSION=${CMAKE_CURRENT_SOURCE_DIR}/long_session.py -P ${CMAKE_CURRENT_SOURCE_DIR}/host_replay.cmake)
# The same with a KB pushed over CAN (`sim --kb FILE`): the session carries the transfer, the replay
# board takes the KB the same way.
add_test(NAME cli.replay_session.host_build_takes_the_recorded_kb_transfer
  COMMAND ${CMAKE_COMMAND} -DFTSKILL=$<TARGET_FILE:ftskill> -DWORK=${ls_out}/host_replay_kb -DPYTHON=/usr/bin/python3
          -DKB=${PROJECT_SOURCE_DIR}/tests/target/two_entry_kb.json
          -DLONG_SESSION=${CMAKE_CURRENT_SOURCE_DIR}/long_session.py -P ${CMAKE_CURRENT_SOURCE_DIR}/host_replay.cmake)
