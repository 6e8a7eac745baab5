# Builds one libFuzzer target with clang++ and runs it a fixed number of times (cmake -P).
#   -DNAME=slcan_line_parser -DSOURCE_DIR=<repo> -DBINARY_DIR=<dir> -DCLANGXX=clang++ -DRUNS=20000
# The target is tests/fuzz/fuzz_NAME.cpp plus the project sources listed in fuzz_NAME.sources
# (one path a line, relative to the repository), linked with support.cpp, under
# -fsanitize=fuzzer,address,undefined. Seeds: tests/fuzz/corpus/NAME/ when it exists (read only;
# new inputs go to a scratch corpus in BINARY_DIR). Fails on any crash, sanitizer report or
# property violation (the target aborts).
set(fuzz_dir ${SOURCE_DIR}/tests/fuzz)
set(exe ${BINARY_DIR}/fuzz_${NAME})
set(sources ${fuzz_dir}/fuzz_${NAME}.cpp ${fuzz_dir}/support.cpp)
if(EXISTS ${fuzz_dir}/fuzz_${NAME}.sources)
  file(STRINGS ${fuzz_dir}/fuzz_${NAME}.sources listed)
  foreach(s ${listed})
    string(STRIP "${s}" s)
    if(s AND NOT s MATCHES "^#")
      list(APPEND sources ${SOURCE_DIR}/${s})
    endif()
  endforeach()
endif()
# Rebuild only when a source is newer than the executable.
set(stale TRUE)
if(EXISTS ${exe})
  set(stale FALSE)
  foreach(s ${sources})
    if(${s} IS_NEWER_THAN ${exe})
      set(stale TRUE)
    endif()
  endforeach()
endif()
if(stale)
  execute_process(
    COMMAND ${CLANGXX} -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
            -Wall -Wextra -Werror
            -I${SOURCE_DIR}/firmware -I${SOURCE_DIR}/platform/include -I${SOURCE_DIR}/drivers
            -I${SOURCE_DIR}/ports/linux -I${SOURCE_DIR}/tests
            ${sources} -o ${exe}
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "building fuzz_${NAME} failed:\n${out}${err}")
  endif()
endif()
set(scratch ${BINARY_DIR}/corpus_${NAME})
file(MAKE_DIRECTORY ${scratch})
set(corpora ${scratch})
if(IS_DIRECTORY ${fuzz_dir}/corpus/${NAME})
  list(APPEND corpora ${fuzz_dir}/corpus/${NAME})
endif()
execute_process(COMMAND ${exe} -runs=${RUNS} -seed=1 -max_len=256 ${corpora}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err WORKING_DIRECTORY ${BINARY_DIR})
string(REGEX MATCH "Done [0-9]+ runs[^\n]*" done "${err}")
message("fuzz_${NAME}: ${done}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "fuzz_${NAME} found a failure (exit ${rc}):\n${err}")
endif()
