# A knowledge base pushed over CAN to a lockstep board: `ftskill sim --target TARGET --kb KB` boots
# the board on blank flash and pushes the KB with the image transfer (ROBOT_TRANSFER / FT_TRANSFER,
# kind 1) while it tares, the board takes it, and one centred insertion completes. The board tells
# its KB only over CAN, so the bus capture is read: the transfer is committed (FT_TRANSFER 0x581,
# command 0x43), and the board's first FT_STATUS after it (0x191, byte 3 PkbCount) counts ENTRIES,
# the KB's size (the GVN-PKB has 16; learning may add entries later).
#   cmake -DFTSKILL=build/host/bin/ftskill -DTARGET=host|qemu:IMAGE -DKB=kb.json -DENTRIES=2 -DWORK=DIR
#         -P sim_flashed_kb.cmake
if(NOT EXISTS "${FTSKILL}")
  message(FATAL_ERROR "no host program at ${FTSKILL}: build the host preset first (cmake --preset host && "
                      "cmake --build --preset host), or set FTSKILL_HOST_PROGRAM in this build tree")
endif()
file(MAKE_DIRECTORY ${WORK})
file(WRITE ${WORK}/centred.csv "dx_mm,dy_mm,drz_deg\n0,0,0\n")
file(REMOVE ${WORK}/flashed_kb.log)
execute_process(COMMAND ${FTSKILL} sim --target ${TARGET} --kb ${KB} --offsets ${WORK}/centred.csv --quiet
                        --capture ${WORK}/flashed_kb.log
                OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
message("${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "ftskill sim --target ${TARGET} --kb ${KB}: exit status ${rc}")
endif()
if(NOT out MATCHES "summary: success 1/1")
  message(FATAL_ERROR "the insertion did not complete with the flashed KB")
endif()
if(NOT out MATCHES "board: [^\n]* over the lockstep link, [1-9][0-9]* ticks")
  message(FATAL_ERROR "the run did not go through the lockstep link")
endif()
file(STRINGS ${WORK}/flashed_kb.log lines REGEX " (191|581)#")
set(status "")
set(committed FALSE)
foreach(line IN LISTS lines)
  if(line MATCHES " 581#43")
    set(committed TRUE)
  elseif(committed AND line MATCHES " 191#")
    list(APPEND status "${line}")
  endif()
endforeach()
if(NOT committed)
  message(FATAL_ERROR "no committed transfer (FT_TRANSFER 43) in the capture ${WORK}/flashed_kb.log")
endif()
list(LENGTH status n)
if(n EQUAL 0)
  message(FATAL_ERROR "no FT_STATUS after the transfer in the capture ${WORK}/flashed_kb.log")
endif()
math(EXPR want "${ENTRIES}" OUTPUT_FORMAT HEXADECIMAL)
string(SUBSTRING "${want}" 2 -1 want)
string(TOUPPER "${want}" want)
string(LENGTH "${want}" len)
if(len EQUAL 1)
  set(want "0${want}")
endif()
# The first FT_STATUS after the commit (still in the boot, before the insertion could learn anything).
list(GET status 0 first)
if(NOT first MATCHES " 191#[0-9A-F][0-9A-F][0-9A-F][0-9A-F][0-9A-F][0-9A-F]${want}")
  message(FATAL_ERROR "the board's first FT_STATUS after the transfer does not count the pushed KB's ${ENTRIES} entries: ${first}")
endif()
message("${n} FT_STATUS frames after the transfer; the first has PkbCount ${ENTRIES}")
