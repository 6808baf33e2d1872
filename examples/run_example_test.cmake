# SPDX-License-Identifier: MIT
# One CI example test (cmake -P): run an example into a fresh folder, then check its outputs.
#   -DEXE=<example> -DCHECK=<check_example_outputs> -DOUT=<folder>
#   -DARGS=<example arguments, '|' separated> -DCHECKS=<checker arguments, '|' separated>
#   -DLAUNCH=<a launcher before the example, '|' separated: mpiexec|-n|2> (optional)
file(REMOVE_RECURSE "${OUT}")
string(REPLACE "|" ";" _args "${ARGS}")
string(REPLACE "|" ";" _checks "${CHECKS}")
string(REPLACE "|" ";" _launch "${LAUNCH}")
execute_process(COMMAND ${_launch} "${EXE}" ${_args} --out "${OUT}" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${EXE} exited with ${rc}")
endif()
execute_process(COMMAND "${CHECK}" "${OUT}" ${_checks} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the outputs in ${OUT} failed their checks (${rc})")
endif()
