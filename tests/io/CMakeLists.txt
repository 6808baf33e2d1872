# SPDX-License-Identifier: MIT
burden_test(test_io SOURCES test_png.cpp test_draw.cpp test_plot.cpp test_vtk.cpp test_csv.cpp
            test_progress.cpp)

# With zlib the encoder's compressed path is tested too, and zlib cross-checks the stored stream.
# Every source of test_io sees the same BURDEN_WITH_ZLIB setting (one definition of encode_png).
find_package(ZLIB QUIET)
if(ZLIB_FOUND)
  target_link_libraries(test_io PRIVATE ZLIB::ZLIB)
  target_compile_definitions(test_io PRIVATE BURDEN_WITH_ZLIB=1)
endif()

# Checkpoints: restarts bit for bit with gas and heat on, refusals, atomic writes (a forked child
# killed mid-write), the stop signal; format versions, against files kept from earlier builds
# (checkpoints/README.md).
burden_test(test_checkpoint SOURCES test_checkpoint.cpp test_checkpoint_versions.cpp)
target_compile_definitions(test_checkpoint PRIVATE BURDEN_CHECKPOINT_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/checkpoints")
