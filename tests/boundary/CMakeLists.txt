# SPDX-License-Identifier: MIT
burden_test(test_boundary SOURCES test_walls.cpp test_box.cpp test_leak.cpp)
