# SPDX-License-Identifier: MIT
# burden::report: the PNG encoder, drawing and plots, and the accuracy table's estimates and the
# settings budget. With zlib (burden::report links it where found) the encoder's compressed path
# is tested too, and zlib cross-checks the stored stream.
burden_test(test_report SOURCES png.cpp draw.cpp plot.cpp accuracy.cpp error_budget.cpp REPORT)
