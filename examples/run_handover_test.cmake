# SPDX-License-Identifier: MIT
# One CI handover test (cmake -P): run one slot driver to its end with periodic checkpoints, then
# restart the other driver from the last checkpoint in a copy of the folder as the first run left
# it, and require what both drivers write (fields, residence times, tracers) to agree with the
# uninterrupted run to a tolerance: two code paths (serial and ranks) agree to round-off, not bit
# for bit (docs/scaling.md). The other driver's own outputs begin at the restart.
#   -DEXE=<first driver> -DLAUNCH=<its launcher, '|' separated; may be empty>
#   -DEXE_OTHER=<second driver> -DLAUNCH_OTHER=<its launcher>
#   -DCHECK=<check_example_outputs> -DREL=<relative tolerance> -DOUT=<folder>
#   -DARGS=<both drivers' arguments, '|' separated> -DCOMMON=<globs of the shared files, '|' separated>
file(REMOVE_RECURSE "${OUT}" "${OUT}_full" "${OUT}_common")
string(REPLACE "|" ";" _args "${ARGS}")
string(REPLACE "|" ";" _launch "${LAUNCH}")
string(REPLACE "|" ";" _other "${LAUNCH_OTHER}")
string(REPLACE "|" ";" _common "${COMMON}")
include("${CMAKE_CURRENT_LIST_DIR}/checkpointed_run.cmake")
execute_process(COMMAND ${_other} "${EXE_OTHER}" ${_args} --out "${OUT}" --restart "${OUT}_full/checkpoint.bin"
                RESULT_VARIABLE rc OUTPUT_VARIABLE log ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT log MATCHES "restarted" OR NOT log MATCHES "the checkpoint is")
  message(FATAL_ERROR "${EXE_OTHER} --restart from ${EXE}'s checkpoint exited with ${rc} or did not say it took it over:\n${log}\n${err}")
endif()
# the reference: the shared files only, as the uninterrupted run left them
set(_n 0)
foreach(g IN LISTS _common)
  file(GLOB _files RELATIVE "${OUT}_full" "${OUT}_full/${g}")
  foreach(f IN LISTS _files)
    file(COPY "${OUT}_full/${f}" DESTINATION "${OUT}_common")
    math(EXPR _n "${_n} + 1")
  endforeach()
endforeach()
if(_n EQUAL 0)
  message(FATAL_ERROR "none of ${COMMON} in ${OUT}_full")
endif()
execute_process(COMMAND "${CHECK}" "${OUT}" --close-to "${OUT}_common" ${REL} RESULT_VARIABLE differ OUTPUT_VARIABLE report)
if(NOT differ EQUAL 0)
  message(FATAL_ERROR "${EXE_OTHER} after ${EXE}'s checkpoint differs from the uninterrupted run beyond ${REL}:\n${report}")
endif()
string(REGEX MATCH "ok: +--close-to[^\n]*" _line "${report}")
message(STATUS "${_line}")
