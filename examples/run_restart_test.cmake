# SPDX-License-Identifier: MIT
# One CI restart test (cmake -P): run an example to its end with periodic checkpoints, keep its
# outputs, restart it from its last checkpoint into the same folder, and require every output
# file to come out byte for byte the same (the summaries aside: they hold run times); then a
# restart with another --seed must be refused, naming the option.
#   -DEXE=<example> -DOUT=<folder> -DARGS=<example arguments, '|' separated>
# On MPI ranks (a restart there agrees to round-off, not bit for bit: docs/scaling.md,
# "Checkpoints across rank counts"):
#   -DLAUNCH=<launcher, '|' separated: mpiexec|-n|2>   the runs' launcher
#   -DCLOSE=<check_example_outputs>|<relative tolerance>[|<columns not compared>] instead of byte
#            equality, every file there and the CSV files equal to the tolerance
#            (check_example_outputs --close-to REF REL --except COLS)
#   -DLAUNCH_OTHER=<launcher on another rank count>    then restart with it too, in the folder as
#            the uninterrupted run left it, compared the same way
#   -DEXTEND=<option|shorter value>   then a run cut short by that option (--discharge-time|0.25),
#            extended by a restart with the full ARGS, must come out byte for byte as the full run
file(REMOVE_RECURSE "${OUT}" "${OUT}_full")
string(REPLACE "|" ";" _args "${ARGS}")
string(REPLACE "|" ";" _launch "${LAUNCH}")
string(REPLACE "|" ";" _close "${CLOSE}")
include("${CMAKE_CURRENT_LIST_DIR}/checkpointed_run.cmake")
execute_process(COMMAND ${_launch} "${EXE}" ${_args} --out "${OUT}" --restart "${OUT}_full/checkpoint.bin"
                RESULT_VARIABLE rc OUTPUT_VARIABLE log)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${EXE} --restart exited with ${rc}")
endif()
if(NOT log MATCHES "restarted")
  message(FATAL_ERROR "${EXE} --restart did not say it restarted:\n${log}")
endif()
# every file of the uninterrupted run (the summaries aside: they hold run times) byte for byte in `dir`
function(compare_bytes dir what)
  file(GLOB_RECURSE _files RELATIVE "${OUT}_full" "${OUT}_full/*")
  set(_compared 0)
  foreach(f IN LISTS _files)
    if(f MATCHES "(^|/)(checkpoint\\.bin|summary\\.txt|summary\\.csv)$")
      continue()
    endif()
    execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files "${OUT}_full/${f}" "${dir}/${f}" RESULT_VARIABLE differ)
    if(NOT differ EQUAL 0)
      message(FATAL_ERROR "${f} differs between the uninterrupted run and ${what}")
    endif()
    math(EXPR _compared "${_compared} + 1")
  endforeach()
  message(STATUS "${_compared} output files the same in ${what}")
endfunction()
# the restarted folder against the uninterrupted one, to the tolerance
function(compare_close dir)
  list(GET _close 0 _check)
  list(GET _close 1 _tol)
  set(_except "")
  list(LENGTH _close _n)
  if(_n GREATER 2)
    list(GET _close 2 _cols)
    set(_except --except "${_cols}")
  endif()
  execute_process(COMMAND "${_check}" "${dir}" --close-to "${OUT}_full" ${_tol} ${_except} RESULT_VARIABLE differ
                  OUTPUT_VARIABLE report)
  if(NOT differ EQUAL 0)
    message(FATAL_ERROR "${dir} differs from the uninterrupted run beyond ${_tol}:\n${report}")
  endif()
  string(REGEX MATCH "ok: +--close-to[^\n]*" _line "${report}")
  message(STATUS "${_line}")
endfunction()
if(CLOSE)
  compare_close("${OUT}")
  if(LAUNCH_OTHER)
    # --out is one of the run's options: the folder again, as the uninterrupted run left it
    string(REPLACE "|" ";" _other "${LAUNCH_OTHER}")
    file(REMOVE_RECURSE "${OUT}")
    file(COPY "${OUT}_full/" DESTINATION "${OUT}")
    execute_process(COMMAND ${_other} "${EXE}" ${_args} --out "${OUT}" --restart "${OUT}_full/checkpoint.bin"
                    RESULT_VARIABLE rc OUTPUT_VARIABLE log ERROR_VARIABLE err)
    if(NOT rc EQUAL 0 OR NOT log MATCHES "restarted")
      message(FATAL_ERROR "${EXE} --restart on another rank count (${LAUNCH_OTHER}) exited with ${rc}:\n${log}\n${err}")
    endif()
    compare_close("${OUT}")
  endif()
else()
  compare_bytes("${OUT}" "the restarted one")
endif()

# a shorter run, extended from its last checkpoint to the full length: the same files
if(EXTEND)
  string(REPLACE "|" ";" _extend "${EXTEND}")
  file(REMOVE_RECURSE "${OUT}_short" "${OUT}_short_end")
  execute_process(COMMAND ${_launch} "${EXE}" ${_args} ${_extend} --out "${OUT}_short" RESULT_VARIABLE rc OUTPUT_QUIET)
  if(NOT rc EQUAL 0 OR NOT EXISTS "${OUT}_short/checkpoint.bin")
    message(FATAL_ERROR "${EXE} with ${_extend} exited with ${rc} or wrote no checkpoint")
  endif()
  file(COPY "${OUT}_short/checkpoint.bin" DESTINATION "${OUT}_short_end")
  execute_process(COMMAND ${_launch} "${EXE}" ${_args} --out "${OUT}_short" --restart "${OUT}_short_end/checkpoint.bin"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE log ERROR_VARIABLE err)
  if(NOT rc EQUAL 0 OR NOT log MATCHES "restarted")
    message(FATAL_ERROR "${EXE} extended past ${_extend} exited with ${rc}:\n${log}\n${err}")
  endif()
  compare_bytes("${OUT}_short" "the one cut short by ${_extend} and extended")
endif()

# the same checkpoint with another option: refused before a step, naming it
execute_process(COMMAND ${_launch} "${EXE}" ${_args} --seed 7 --out "${OUT}_other" --restart "${OUT}_full/checkpoint.bin"
                RESULT_VARIABLE rc OUTPUT_VARIABLE log ERROR_VARIABLE err)
if(rc EQUAL 0)
  message(FATAL_ERROR "${EXE} restarted with another --seed (and --out) than its checkpoint's:\n${log}")
endif()
if(NOT err MATCHES "--seed: '7' here, '1' in the checkpoint" OR NOT err MATCHES "--out: ")
  message(FATAL_ERROR "${EXE}'s refusal of other options does not name them:\n${err}")
endif()
message(STATUS "a restart with other options refused: ${err}")
