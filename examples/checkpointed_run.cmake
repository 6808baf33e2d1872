# SPDX-License-Identifier: MIT
# Included by the restart and handover tests (cmake -P): run ${EXE} (behind ${_launch}) with
# ${_args} into ${OUT} to its end, require a checkpoint there, and keep the folder as the
# uninterrupted run left it in ${OUT}_full.
execute_process(COMMAND ${_launch} "${EXE}" ${_args} --out "${OUT}" RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${EXE} exited with ${rc}")
endif()
if(NOT EXISTS "${OUT}/checkpoint.bin")
  message(FATAL_ERROR "${EXE} wrote no checkpoint to ${OUT}/checkpoint.bin")
endif()
file(COPY "${OUT}/" DESTINATION "${OUT}_full")
