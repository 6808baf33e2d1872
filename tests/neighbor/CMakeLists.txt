# SPDX-License-Identifier: MIT
burden_test(test_neighbor SOURCES verlet_pairs.cpp history.cpp list_build.cpp)
