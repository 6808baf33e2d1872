# SPDX-License-Identifier: MIT
# fields.cpp writes the field maps through report/field_output.hpp
burden_test(test_analysis SOURCES test_bed_measures.cpp sticking.cpp fields.cpp tracers.cpp approach.cpp thermal_history.cpp
            REPORT)
