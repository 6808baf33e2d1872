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
