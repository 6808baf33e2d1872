# SPDX-License-Identifier: MIT
burden_test(test_contact SOURCES elastic_impact.cpp restitution.cpp energy_box.cpp oblique.cpp rolling.cpp cohesion.cpp sintering.cpp momentum.cpp lanes.cpp OPENMP)
