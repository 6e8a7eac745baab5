# Runs `ftskill sim` twice with the same settings and seed and requires byte-identical captures
# (cmake -P). -DFTSKILL=path -DOUT=dir -DFORMAT=log|pcap
foreach(run a b)
  execute_process(COMMAND ${FTSKILL} sim --monte-carlo 1 --seed 7 --max-offset 1,1,0.8 --quiet
                          --capture ${OUT}/det_${run}.${FORMAT} --json ${OUT}/det_${run}.json
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0 AND NOT rc EQUAL 1)
    message(FATAL_ERROR "ftskill sim failed (${rc}):\n${out}${err}")
  endif()
endforeach()
file(SIZE ${OUT}/det_a.${FORMAT} size)
if(size LESS 1000)
  message(FATAL_ERROR "capture too small (${size} bytes)")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT}/det_a.${FORMAT} ${OUT}/det_b.${FORMAT} RESULT_VARIABLE diff)
if(NOT diff EQUAL 0)
  message(FATAL_ERROR "captures of two identical runs differ")
endif()
