# SPDX-License-Identifier: MIT
find_package(benchmark REQUIRED)

function(burden_bench name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE burden::burden burden_project_options benchmark::benchmark)
  if(TARGET burden::openmp)
    target_link_libraries(${name} PRIVATE burden::openmp)
  endif()
endfunction()

burden_bench(bench_kernels kernels.cpp)
burden_bench(bench_slot_bed slot_bed.cpp)
burden_bench(bench_chute chute.cpp)
burden_bench(bench_drag drag.cpp)
target_compile_definitions(bench_chute PRIVATE
  BURDEN_CHUTE_DATA="${PROJECT_SOURCE_DIR}/../shared/anchors/lammps-chute/data.chute")
burden_bench(bench_gas gas.cpp)
burden_bench(bench_heat heat.cpp)
burden_bench(bench_gas_share gas_share.cpp)
burden_bench(bench_slot_heat slot_heat.cpp)
burden_bench(bench_checkpoint checkpoint.cpp)

# Error against run time (issue 6): a plain main, no Google Benchmark. --quick is the CI cut
# (labels "bench;slow": the release test preset runs it, asan skips it); the full mode is run by
# hand and its outputs committed (docs/accuracy.md, include/burden/report/accuracy_table.hpp).
add_executable(bench_accuracy accuracy.cpp)
target_link_libraries(bench_accuracy PRIVATE burden::burden burden::report burden_project_options)
find_package(CLI11 CONFIG QUIET)
if(TARGET CLI11::CLI11)  # the slot_thesis case builds rs_slot's scene from examples/rs_slot_setup.hpp
  target_link_libraries(bench_accuracy PRIVATE CLI11::CLI11)
  target_compile_definitions(bench_accuracy PRIVATE BURDEN_ACCURACY_WITH_RS_SLOT=1)
endif()
if(BURDEN_BUILD_TESTS)
  add_test(NAME "bench: accuracy quick"
           COMMAND bench_accuracy --quick --out ${CMAKE_CURRENT_BINARY_DIR}/accuracy_quick)
  set_tests_properties("bench: accuracy quick" PROPERTIES LABELS "bench;slow" TIMEOUT 180)
endif()
