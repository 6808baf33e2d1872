# SPDX-License-Identifier: MIT
# One CI migration test (cmake -P): a slot driver of this build restarts a checkpoint kept from
# an older build (tests/io/checkpoints/<folder>: its checkpoint.bin, taken 0.15 s into the tiny
# run's discharge, beside the files that build's uninterrupted run wrote) in a copy of that
# folder, and must write those files again as that build did, then restart once more from the
# checkpoint it wrote itself on the way (this build's format) and write them again.
#   -DEXE=<driver> -DLAUNCH=<its launcher, '|' separated; may be empty> -DFIXTURE=<folder>
#   -DOUT=<work folder> -DNAME=<the --out the old run was given (the options record it)>
#   -DARGS=<the old run's arguments but --out, '|' separated> -DMIGRATED=<ON: says it migrated>
#   -DCHECK=<check_example_outputs>|<relative tolerance>[|<columns not compared>]: instead of
#            byte equality, the old build's CSV files to that tolerance (a run on ranks)
#   -DONLY=<globs, '|' separated>: compare these of the old build's files only (a run the other
#            driver takes over: the files both write)
file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}")
file(COPY "${FIXTURE}/" DESTINATION "${OUT}/${NAME}")
set(_ref "${FIXTURE}")
if(ONLY)
  set(_ref "${OUT}/reference")
  string(REPLACE "|" ";" _only "${ONLY}")
  foreach(g IN LISTS _only)
    file(GLOB _files "${FIXTURE}/${g}")
    if(NOT _files)
      message(FATAL_ERROR "no ${g} in ${FIXTURE}")
    endif()
    file(COPY ${_files} DESTINATION "${_ref}")
  endforeach()
endif()
string(REPLACE "|" ";" _args "${ARGS}")
string(REPLACE "|" ";" _launch "${LAUNCH}")
string(REPLACE "|" ";" _check "${CHECK}")
# what the old build wrote, compared after each restart
function(compare what)
  if(CHECK)
    list(GET _check 0 _exe)
    list(GET _check 1 _tol)
    set(_except "")
    list(LENGTH _check _n)
    if(_n GREATER 2)
      list(GET _check 2 _cols)
      set(_except --except "${_cols}")
    endif()
    execute_process(COMMAND "${_exe}" "${OUT}/${NAME}" --close-to "${_ref}" ${_tol} ${_except}
                    RESULT_VARIABLE differ OUTPUT_VARIABLE report)
    if(NOT differ EQUAL 0)
      message(FATAL_ERROR "${what} differs from the old build's run beyond ${_tol}:\n${report}")
    endif()
    string(REGEX MATCH "ok: +--close-to[^\n]*" _line "${report}")
    message(STATUS "${what}: ${_line}")
  else()
    file(GLOB_RECURSE _files RELATIVE "${_ref}" "${_ref}/*")
    set(_n 0)
    foreach(f IN LISTS _files)
      if(f STREQUAL "checkpoint.bin")
        continue()
      endif()
      execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files "${_ref}/${f}" "${OUT}/${NAME}/${f}" RESULT_VARIABLE d)
      if(NOT d EQUAL 0)
        message(FATAL_ERROR "${f} differs between the old build's run and ${what}")
      endif()
      math(EXPR _n "${_n} + 1")
    endforeach()
    message(STATUS "${what}: ${_n} files byte for byte the old build's")
  endif()
endfunction()
# the old checkpoint; this build writes its own at step 12000 (the slot drivers: 0.3 s of discharge)
execute_process(COMMAND ${_launch} "${EXE}" ${_args} --out "${NAME}" --restart "${NAME}/checkpoint.bin"
                        --checkpoint-every 12000steps
                WORKING_DIRECTORY "${OUT}" RESULT_VARIABLE rc OUTPUT_VARIABLE log ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT log MATCHES "restarted from" OR NOT log MATCHES "format version 1")
  message(FATAL_ERROR "${EXE} --restart of ${FIXTURE} exited with ${rc} or did not say what it restarted:\n${log}\n${err}")
endif()
if(MIGRATED AND NOT log MATCHES "layout of format version 1, migrated")
  message(FATAL_ERROR "${EXE} did not say it migrated ${FIXTURE}:\n${log}")
endif()
compare("the restart from the old checkpoint")
# this build's own checkpoint of the migrated run
execute_process(COMMAND ${_launch} "${EXE}" ${_args} --out "${NAME}" --restart "${NAME}/checkpoint.bin"
                WORKING_DIRECTORY "${OUT}" RESULT_VARIABLE rc OUTPUT_VARIABLE log ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT log MATCHES "restarted from[^\n]*format version 2")
  message(FATAL_ERROR "${EXE} --restart from its own checkpoint of the migrated run exited with ${rc}:\n${log}\n${err}")
endif()
compare("the restart from this build's checkpoint of it")
