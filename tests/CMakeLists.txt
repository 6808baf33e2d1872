# SPDX-License-Identifier: MIT
find_package(Catch2 2 REQUIRED)
include(Catch)

add_library(burden_catch_main OBJECT catch_main.cpp)
target_link_libraries(burden_catch_main PUBLIC Catch2::Catch2)

# burden_test(<name> SOURCES <files...> [LABELS <labels...>] [OPENMP] [LANES] [REPORT])
# One executable per area; every TEST_CASE becomes its own CTest test.
# Under the sanitizers (build type Asan) the tests build the contact loop's scalar path only
# (BURDEN_SIMD=0): the SIMD lanes' always-inlined templates compile 6 times slower there (130 s
# against 21 s for one solver test), which would take CI past its time. LANES keeps them on: the
# lane tests check the vector path under the sanitizers too. REPORT links burden::report (plots,
# PNGs, the accuracy table).
function(burden_test name)
  cmake_parse_arguments(T "OPENMP;LANES;REPORT" "" "SOURCES;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES} $<TARGET_OBJECTS:burden_catch_main>)
  target_link_libraries(${name} PRIVATE burden::burden burden_project_options Catch2::Catch2)
  if(CMAKE_BUILD_TYPE STREQUAL "Asan" AND NOT T_LANES)
    target_compile_definitions(${name} PRIVATE BURDEN_SIMD=0)
  endif()
  if(T_REPORT)
    target_link_libraries(${name} PRIVATE burden::report)
  endif()
  if(T_OPENMP AND TARGET burden::openmp)
    target_link_libraries(${name} PRIVATE burden::openmp)
  endif()
  set(_labels ${T_LABELS})
  if(NOT _labels)
    set(_labels unit)
  endif()
  catch_discover_tests(${name} TEST_PREFIX "${name}: " PROPERTIES LABELS "${_labels}"
                       DISCOVERY_TIMEOUT 60)
endfunction()

# Every test folder mirrors include/burden/.
# stiff/ is the suite of stiff and extreme cases and the fuzz test, across the areas.
foreach(area core contact neighbor boundary fluid io analysis report scenes system drag heat stage recurrence parallel stiff)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
