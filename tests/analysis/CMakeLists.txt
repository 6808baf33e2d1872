# SPDX-License-Identifier: MIT
burden_test(test_analysis SOURCES test_bed_measures.cpp sticking.cpp fields.cpp accuracy.cpp error_budget.cpp tracers.cpp approach.cpp thermal_history.cpp)
