# SPDX-License-Identifier: MIT
# Issue 6's stiff and extreme cases and the fuzz-style robustness test.
burden_test(test_stiff SOURCES contact.cpp fluid_heat.cpp boundary_scenes.cpp test_fuzz.cpp LABELS unit stiff)
# UBSan's -fsanitize=undefined leaves out float-to-int overflow; the scene builders cast sizes
# computed in floating point (grid cells from a radius), so the sanitizer build checks it here.
if(CMAKE_BUILD_TYPE STREQUAL "Asan")
  target_compile_options(test_stiff PRIVATE -fsanitize=float-cast-overflow)
  target_link_options(test_stiff PRIVATE -fsanitize=float-cast-overflow)
endif()
