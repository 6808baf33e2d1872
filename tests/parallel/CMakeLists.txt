# SPDX-License-Identifier: MIT
# The decomposition, the comm policies' serial half and the exchange need no MPI (label unit).
burden_test(test_parallel SOURCES decomposition.cpp exchange.cpp)

# Each MPI test runs on 1, 2 (and 3) ranks against a serial Solver on rank 0 (label mpi); only
# with MPI.
if(TARGET burden::mpi)
  # Two ranks on a CI box of two cores (or fewer) need oversubscription, and a waiting rank had
  # better yield its core; a root CI container needs Open MPI's run-as-root consent.
  set(_mpi_env "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1;OMPI_MCA_mpi_yield_when_idle=1")
  # burden_mpi_run(<test name> <target> <ranks> <timeout s> [args...]): one mpiexec run of target
  function(burden_mpi_run name target np timeout)
    add_test(NAME "${name}"
             COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${np} ${MPIEXEC_PREFLAGS}
                     $<TARGET_FILE:${target}> ${MPIEXEC_POSTFLAGS} ${ARGN})
    set_tests_properties("${name}" PROPERTIES LABELS mpi ENVIRONMENT "${_mpi_env}" TIMEOUT ${timeout} PROCESSORS ${np})
  endfunction()
  # burden_mpi_test(<target> <source> TIMEOUT <s> RANKS <n>...): the executable and its "<target>: np<n>" runs
  function(burden_mpi_test target source)
    cmake_parse_arguments(T "" "TIMEOUT" "RANKS" ${ARGN})
    add_executable(${target} ${source})
    target_link_libraries(${target} PRIVATE burden::mpi burden_project_options)
    if(CMAKE_BUILD_TYPE STREQUAL "Asan")  # the scalar contact path only (tests/CMakeLists.txt)
      target_compile_definitions(${target} PRIVATE BURDEN_SIMD=0)
    endif()
    foreach(np ${T_RANKS})
      burden_mpi_run("${target}: np${np}" ${target} ${np} ${T_TIMEOUT})
    endforeach()
  endfunction()

  # The DEM bed, periodic and balanced scenes, gas and gas with heat, restarts, refusals; np3: the
  # middle rank has two neighbours (oversubscribed on a small box: ~100 s on 2 busy cores)
  burden_mpi_test(test_parallel_mpi mpi_bed.cpp TIMEOUT 300 RANKS 1 2 3)
  if(TARGET burden::openmp)  # threads inside each rank (only beds of 2048+ particles per rank use them)
    target_link_libraries(test_parallel_mpi PRIVATE burden::openmp)
    # 2 ranks x 2 threads on a 4,320-sphere bed against a threaded serial run
    burden_mpi_run("test_parallel_mpi: np2 omp" test_parallel_mpi 2 300 --omp 30 2 2000)
  endif()
  # Heat without gas across ranks: temperatures, rates and sum m c T against the serial run
  burden_mpi_test(test_parallel_heat_mpi mpi_heat.cpp TIMEOUT 180 RANKS 1 2)
  # Particles removed and added during a run (a scripted discharge and charge) against the serial run
  burden_mpi_test(test_parallel_addrm_mpi mpi_addrm.cpp TIMEOUT 180 RANKS 1 2 3)
  # The slot study (screws, charger, gas and heat) on the ranks against the serial SlotStudy
  burden_mpi_test(test_parallel_slot_mpi mpi_slot.cpp TIMEOUT 300 RANKS 1 2 3)
  # Output across ranks (parallel/output.hpp): one .vtp piece per rank, the .pvtp and .pvd on
  # rank 0, the gas once, CSV rows of reductions written by rank 0, read back
  burden_mpi_test(test_parallel_output_mpi mpi_output.cpp TIMEOUT 120 RANKS 1 2)
  # What the ranks must agree on besides the step: auto_dt's dt, the time-step checks of added
  # particles, and a non-finite state on one rank restoring every rank to the same good state
  burden_mpi_test(test_parallel_state_mpi mpi_state.cpp TIMEOUT 120 RANKS 1 2)
  # The gas mesh split in bands of rows over the ranks: the SIMPLEC solve against the whole mesh's
  burden_mpi_test(test_parallel_gas_mpi mpi_gas.cpp TIMEOUT 120 RANKS 1 2 3)
endif()
