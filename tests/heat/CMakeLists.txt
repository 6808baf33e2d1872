# SPDX-License-Identifier: MIT
burden_test(test_heat SOURCES convection.cpp conduction.cpp pfp.cpp radiation.cpp wall.cpp bad_input.cpp)
burden_test(test_heat_integration SOURCES integration.cpp engine.cpp)
if(TARGET burden::openmp)  # the thread-count case needs Eigen's OpenMP path
  target_link_libraries(test_heat_integration PRIVATE burden::openmp)
endif()
# Its own executable (not test_heat): it builds in seconds where test_heat takes minutes.
burden_test(test_pfp_table SOURCES pfp_table.cpp)
