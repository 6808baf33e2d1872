# SPDX-License-Identifier: MIT
# cmake -DBUILD=<build dir> -DPREFIX=<scratch prefix> -P install_core_only.cmake
# Installs the core component alone and checks that no reporting came with it.
file(REMOVE_RECURSE ${PREFIX})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD} --prefix ${PREFIX} --component core
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install --component core failed (${rc})")
endif()
if(NOT EXISTS ${PREFIX}/include/burden/solver.hpp)
  message(FATAL_ERROR "the core component did not install include/burden/solver.hpp")
endif()
file(GLOB_RECURSE _report RELATIVE ${PREFIX} ${PREFIX}/*report* ${PREFIX}/*png* ${PREFIX}/*plot*)
if(_report)
  message(FATAL_ERROR "the core component installed reporting: ${_report}")
endif()
message(STATUS "core component: no reporting installed")
