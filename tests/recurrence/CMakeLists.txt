# SPDX-License-Identifier: MIT
burden_test(test_recurrence SOURCES replay.cpp recorder.cpp)
