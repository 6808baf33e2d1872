# SPDX-License-Identifier: MIT
burden_test(test_core SOURCES bad_input.cpp composition.cpp user_api.cpp)

# "Must not compile": reading the temperature of a DEM-only solver is a compile error. The test
# builds an EXCLUDE_FROM_ALL target and passes only if that build fails (WILL_FAIL); the control,
# the same file with a model that declares the temperature field, must build, so the failure is
# the missing field and nothing else.
add_executable(must_not_compile_temperature EXCLUDE_FROM_ALL must_not_compile/temperature.cpp)
add_executable(must_compile_temperature_control EXCLUDE_FROM_ALL must_not_compile/temperature_control.cpp)
foreach(t must_not_compile_temperature must_compile_temperature_control)
  target_link_libraries(${t} PRIVATE burden::burden burden_project_options)
  add_test(NAME "compile: ${t}"
           COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target ${t} --config $<CONFIG>)
  # both build in the same tree: never at the same time
  set_tests_properties("compile: ${t}" PROPERTIES LABELS "unit;compile" RESOURCE_LOCK burden_build_tree)
endforeach()
set_tests_properties("compile: must_not_compile_temperature" PROPERTIES WILL_FAIL TRUE)
