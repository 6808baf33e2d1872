# SPDX-License-Identifier: MIT
# Issue 6's stiff and extreme cases and the fuzz-style robustness test.
burden_test(test_stiff SOURCES contact.cpp fluid_heat.cpp LABELS unit stiff)
