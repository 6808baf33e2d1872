# SPDX-License-Identifier: MIT
burden_test(test_contact SOURCES elastic_impact.cpp restitution.cpp contact_point.cpp mixing.cpp energy_box.cpp oblique.cpp rolling.cpp cohesion.cpp sintering.cpp momentum.cpp OPENMP)
# the vector path against the scalar one: its own executable, so that it keeps its lanes under
# the sanitizers (tests/CMakeLists.txt)
burden_test(test_lanes SOURCES lanes.cpp OPENMP LANES)
