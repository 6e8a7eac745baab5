# `ftskill sim --monitor som:MAP` end to end: a map trained on the cell's own contacts (ftskill sim
# --trace, ftskill som train/label/export at the board's full scales) goes onto the board over CAN,
# the monitor runs on every contact sample during the insertions and its FT_MONITOR reports reach
# the harness (the "monitor:" line, the JSON) and `ftskill capture` (each insertion's "monitor"); a map trained with other full scales is refused by
# the board with a message naming the axis (exit 3).
#   cmake -DFTSKILL=ftskill -DPYTHON=python3 -DWORK=DIR [-DTARGET=builtin|host] -P sim_monitor.cmake
if(NOT DEFINED TARGET)
  set(TARGET builtin)
endif()
file(MAKE_DIRECTORY ${WORK})
file(WRITE ${WORK}/offsets.csv "dx_mm,dy_mm,drz_deg\n0.3,0,0\n-0.4,0.2,0.5\n0.5,-0.3,-0.6\n")
function(run)
  execute_process(COMMAND ${ARGN} OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "exit status ${rc}: ${ARGN}\n${out}${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
endfunction()
set(fs --full-scale 2,0.4,0.4)
run(${FTSKILL} sim ${fs} --offsets ${WORK}/offsets.csv --trace ${WORK}/trace.csv --quiet)
# The trace's settled wrench after every motion, as `ftskill som` data (one run an insertion).
run(${PYTHON} -c "import csv,sys
rows=[r for r in csv.DictReader(open(sys.argv[1])) if r['insertion']!='0']
with open(sys.argv[2],'w') as f:
    f.write('fx,fy,fz,mx,my,mz,label,run\\n')
    for r in rows: f.write(','.join(r[k] for k in ('fx_n','fy_n','fz_n','mx_nm','my_nm','mz_nm'))+',contact,'+r['insertion']+'\\n')
" ${WORK}/trace.csv ${WORK}/data.csv)
run(${FTSKILL} som train --data ${WORK}/data.csv --size 6x4 --force-full-scale 2 --torque-full-scale 0.4
    --order 500,0.05,3 --tune 2000,0.02,1 --seed 3 --out ${WORK}/map.json)
run(${FTSKILL} som label --map ${WORK}/map.json --data ${WORK}/data.csv --out ${WORK}/labelled.json)
run(${FTSKILL} som export --map ${WORK}/labelled.json --board ${WORK}/map.som)
run(${FTSKILL} sim ${fs} --target ${TARGET} --offsets ${WORK}/offsets.csv --monitor som:${WORK}/map.som
    --json ${WORK}/run.json --capture ${WORK}/run.log --quiet)
if(NOT out MATCHES "summary: success 3/3")
  message(FATAL_ERROR "the insertions did not all succeed with the monitor reporting:\n${out}")
endif()
if(NOT out MATCHES "monitor: [1-9][0-9]* reports, [1-9][0-9]* in contact")
  message(FATAL_ERROR "no monitor reports in contact:\n${out}")
endif()
file(READ ${WORK}/run.json json)
string(JSON reports GET "${json}" insertions 0 monitor reports)
string(JSON trace_length LENGTH "${json}" insertions 0 monitor trace)
if(reports LESS 1 OR trace_length LESS 1)
  message(FATAL_ERROR "insertion 1 has no monitor reports or winner trace in ${WORK}/run.json")
endif()
# The capture analyser finds the same reports in the capture, insertion by insertion.
run(${FTSKILL} capture ${WORK}/run.log --json ${WORK}/capture.json)
file(READ ${WORK}/capture.json cap)
string(JSON captured GET "${cap}" insertions 0 monitor reports)
# The two draw an insertion's edges a frame apart (the harness from just before its insert
# command, the analyser from the command on the bus; both to the FT_STOP): a report either way.
math(EXPR gap "${captured} - ${reports}")
if(gap GREATER 2 OR gap LESS -2)
  message(FATAL_ERROR "ftskill capture counts ${captured} monitor reports in insertion 1, the harness ${reports}")
endif()
# The board's own check: the default full scales (Mz 0.04 N m) are not the map's 0.4.
execute_process(COMMAND ${FTSKILL} sim --target ${TARGET} --offsets ${WORK}/offsets.csv --monitor som:${WORK}/map.som --quiet
                OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
if(NOT rc EQUAL 3 OR NOT err MATCHES "--monitor som:.*configuration mismatch .*full scale of Mz")
  message(FATAL_ERROR "a map of other full scales: exit ${rc}, expected 3 naming Mz\n${out}${err}")
endif()
message("monitor: ${reports} reports in insertion 1, a winner trace of ${trace_length} units; the mismatched map refused")
