ftskill_add_cpputest(test_canio SOURCES canio_test.cpp LINK ftskill_canio ftskill_capture)
target_compile_definitions(test_canio PRIVATE FTSKILL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# tests/CMakeLists.txt walks only firmware/drivers/ports/build: the CAN interop tests, the fuzz
# targets and the CAN host benchmark are added from here (guarded: another folder may add them).
foreach(dir interop/can interop/robot fuzz bench/can)
  if(EXISTS ${PROJECT_SOURCE_DIR}/tests/${dir}/CMakeLists.txt)
    string(REPLACE "/" "_" marker ${dir})
    get_property(done GLOBAL PROPERTY FTSKILL_ADDED_${marker})
    if(NOT done)
      set_property(GLOBAL PROPERTY FTSKILL_ADDED_${marker} TRUE)
      add_subdirectory(${PROJECT_SOURCE_DIR}/tests/${dir} ${CMAKE_BINARY_DIR}/tests/${dir})
    endif()
  endif()
endforeach()

# `ftskill can decode` reads logs with the capture reader's parser (docs/can-protocol.md, "Captures"):
# what `ftskill capture` accepts (blank lines, any fraction digits, '.' between bytes, a direction)
# decodes; a CAN FD or error frame is refused naming the line, as a malformed line is.
set(canio_out ${CMAKE_CURRENT_BINARY_DIR})
file(WRITE ${canio_out}/decode_good.log "(1700000000.123456) can0 101#9201050164000100\n\n   \n(1700000000.12346) can0 101#92.01.05.01.64.00.01.00 R\n")
file(WRITE ${canio_out}/decode_fd.log "(1700000000.123456) can0 101#9201050164000100\n(1700000000.200000) can0 123##1AABB\n")
file(WRITE ${canio_out}/decode_bad.log "(1700000000.123456) can0 101#C3F\n")
ftskill_cli_test(can.decode_reads_what_the_capture_reader_reads RC 0 ARGS can decode ${canio_out}/decode_good.log
  OUT "1700000000.123456 101 FT_MOTION.*1700000000.123460 101 FT_MOTION")
ftskill_cli_test(can.decode_refuses_a_can_fd_frame_naming_the_line RC 3 ARGS can decode ${canio_out}/decode_fd.log
  OUT "decode_fd.log:2: a CAN FD frame: ftskill frames are classic CAN")
ftskill_cli_test(can.decode_names_the_line_and_column_of_a_malformed_line RC 3 ARGS can decode ${canio_out}/decode_bad.log
  OUT "decode_bad.log:1: column 32: data byte with an odd number of hex digits")
