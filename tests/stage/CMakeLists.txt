# SPDX-License-Identifier: MIT
burden_test(test_stage SOURCES stages.cpp)
