# SPDX-License-Identifier: MIT
# One CI restart test (cmake -P): run an example to its end with periodic checkpoints, keep its
# outputs, restart it from its last checkpoint into the same folder, and require every output
# file to come out byte for byte the same (the summaries aside: they hold run times); then a
# restart with another --seed must be refused, naming the option.
#   -DEXE=<example> -DOUT=<folder> -DARGS=<example arguments, '|' separated>
file(REMOVE_RECURSE "${OUT}" "${OUT}_full")
string(REPLACE "|" ";" _args "${ARGS}")
execute_process(COMMAND "${EXE}" ${_args} --out "${OUT}" RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${EXE} exited with ${rc}")
endif()
if(NOT EXISTS "${OUT}/checkpoint.bin")
  message(FATAL_ERROR "${EXE} wrote no checkpoint to ${OUT}/checkpoint.bin")
endif()
file(COPY "${OUT}/" DESTINATION "${OUT}_full")
execute_process(COMMAND "${EXE}" ${_args} --out "${OUT}" --restart "${OUT}_full/checkpoint.bin"
                RESULT_VARIABLE rc OUTPUT_VARIABLE log)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${EXE} --restart exited with ${rc}")
endif()
if(NOT log MATCHES "restarted")
  message(FATAL_ERROR "${EXE} --restart did not say it restarted:\n${log}")
endif()
file(GLOB_RECURSE _files RELATIVE "${OUT}_full" "${OUT}_full/*")
set(_compared 0)
foreach(f IN LISTS _files)
  if(f MATCHES "(^|/)(checkpoint\\.bin|summary\\.txt|summary\\.csv)$")
    continue()
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files "${OUT}_full/${f}" "${OUT}/${f}" RESULT_VARIABLE differ)
  if(NOT differ EQUAL 0)
    message(FATAL_ERROR "${f} differs between the uninterrupted run and the restarted one")
  endif()
  math(EXPR _compared "${_compared} + 1")
endforeach()
message(STATUS "${_compared} output files the same after the restart")

# the same checkpoint with another option: refused before a step, naming it
execute_process(COMMAND "${EXE}" ${_args} --seed 7 --out "${OUT}_other" --restart "${OUT}_full/checkpoint.bin"
                RESULT_VARIABLE rc OUTPUT_VARIABLE log ERROR_VARIABLE err)
if(rc EQUAL 0)
  message(FATAL_ERROR "${EXE} restarted with another --seed (and --out) than its checkpoint's:\n${log}")
endif()
if(NOT err MATCHES "--seed: '7' here, '1' in the checkpoint" OR NOT err MATCHES "--out: ")
  message(FATAL_ERROR "${EXE}'s refusal of other options does not name them:\n${err}")
endif()
message(STATUS "a restart with other options refused: ${err}")
