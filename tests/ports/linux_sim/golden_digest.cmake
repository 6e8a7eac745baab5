# The golden digest of a short `ftskill sim` run (cmake -P): runs the simulation and requires the
# SHA-256 of its candump capture (and, with RECORD_DIGEST, of its --record session) to equal the
# digest recorded when the behaviour was last meant to change. A refactoring must keep every digest;
# a change of behaviour updates the digest in tests/ports/linux_sim/CMakeLists.txt in the same commit
# and says why.
#   -DFTSKILL=path -DOUT=dir -DNAME=name -DARGS=a|b|c -DEXPECT_RC=n -DDIGEST=hex [-DRECORD_DIGEST=hex]
#   [-DFORMAT=log|pcap] (the capture's format, log by default)
string(REPLACE "|" ";" args "${ARGS}")
if(NOT DEFINED FORMAT)
  set(FORMAT log)
endif()
set(capture ${OUT}/golden_${NAME}.${FORMAT})
set(record_args "")
if(DEFINED RECORD_DIGEST)
  set(record ${OUT}/golden_${NAME}.session)
  set(record_args --record ${record})
endif()
file(REMOVE ${capture} ${record})
execute_process(COMMAND ${FTSKILL} sim ${args} --quiet --capture ${capture} ${record_args}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL EXPECT_RC)
  message(FATAL_ERROR "ftskill sim ${args}: exit ${rc}, expected ${EXPECT_RC}\n${out}${err}")
endif()
set(failures "")
file(SHA256 ${capture} got)
if(NOT got STREQUAL DIGEST)
  string(APPEND failures "capture ${capture}\n  sha256 ${got}\n  golden ${DIGEST}\n")
endif()
if(DEFINED RECORD_DIGEST)
  file(SHA256 ${record} got_record)
  if(NOT got_record STREQUAL RECORD_DIGEST)
    string(APPEND failures "session ${record}\n  sha256 ${got_record}\n  golden ${RECORD_DIGEST}\n")
  endif()
endif()
if(failures)
  message(FATAL_ERROR "ftskill sim ${args}: the run is no longer the golden one:\n${failures}${out}")
endif()
message(STATUS "golden ${NAME}: ${got}")
