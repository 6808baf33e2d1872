# SPDX-License-Identifier: MIT
burden_test(test_io SOURCES test_vtk.cpp test_csv.cpp test_progress.cpp)

# Checkpoints: restarts bit for bit with gas and heat on, refusals, atomic writes (a forked child
# killed mid-write), the stop signal; format versions, against files kept from earlier builds
# (checkpoints/README.md).
burden_test(test_checkpoint SOURCES test_checkpoint.cpp test_checkpoint_versions.cpp)
target_compile_definitions(test_checkpoint PRIVATE BURDEN_CHECKPOINT_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/checkpoints")
