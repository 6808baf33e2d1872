# SPDX-License-Identifier: MIT
# The decomposition, the comm policies' serial half and the exchange need no MPI (label unit).
burden_test(test_parallel SOURCES decomposition.cpp exchange.cpp)

# The same bed on 1 and 2 ranks against a serial Solver run on rank 0 (label mpi); only with MPI.
if(TARGET burden::mpi)
  add_executable(test_parallel_mpi mpi_bed.cpp)
  target_link_libraries(test_parallel_mpi PRIVATE burden::mpi burden_project_options)
  if(TARGET burden::openmp)  # threads inside each rank (only beds of 2048+ particles per rank use them)
    target_link_libraries(test_parallel_mpi PRIVATE burden::openmp)
  endif()
  # Two ranks on a CI box of two cores (or fewer) need oversubscription, and a waiting rank had
  # better yield its core; a root CI container needs Open MPI's run-as-root consent.
  set(_mpi_env "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1;OMPI_MCA_mpi_yield_when_idle=1")
  # np3: the middle rank has two neighbours (oversubscribed on a small box: ~100 s on 2 busy cores)
  foreach(np 1 2 3)
    add_test(NAME "test_parallel_mpi: np${np}"
             COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${np} ${MPIEXEC_PREFLAGS}
                     $<TARGET_FILE:test_parallel_mpi> ${MPIEXEC_POSTFLAGS})
    set_tests_properties("test_parallel_mpi: np${np}" PROPERTIES LABELS mpi ENVIRONMENT "${_mpi_env}"
                         TIMEOUT 300 PROCESSORS ${np})
  endforeach()
  # Heat without gas across ranks: temperatures, rates and sum m c T against the serial run
  add_executable(test_parallel_heat_mpi mpi_heat.cpp)
  target_link_libraries(test_parallel_heat_mpi PRIVATE burden::mpi burden_project_options)
  foreach(np 1 2)
    add_test(NAME "test_parallel_heat_mpi: np${np}"
             COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${np} ${MPIEXEC_PREFLAGS}
                     $<TARGET_FILE:test_parallel_heat_mpi> ${MPIEXEC_POSTFLAGS})
    set_tests_properties("test_parallel_heat_mpi: np${np}" PROPERTIES LABELS mpi ENVIRONMENT "${_mpi_env}"
                         TIMEOUT 180 PROCESSORS ${np})
  endforeach()
  # Particles removed and added during a run (a scripted discharge and charge) against the serial run
  add_executable(test_parallel_addrm_mpi mpi_addrm.cpp)
  target_link_libraries(test_parallel_addrm_mpi PRIVATE burden::mpi burden_project_options)
  foreach(np 1 2 3)
    add_test(NAME "test_parallel_addrm_mpi: np${np}"
             COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${np} ${MPIEXEC_PREFLAGS}
                     $<TARGET_FILE:test_parallel_addrm_mpi> ${MPIEXEC_POSTFLAGS})
    set_tests_properties("test_parallel_addrm_mpi: np${np}" PROPERTIES LABELS mpi ENVIRONMENT "${_mpi_env}"
                         TIMEOUT 180 PROCESSORS ${np})
  endforeach()
  # The slot study (screws, charger, gas and heat) on the ranks against the serial SlotStudy
  add_executable(test_parallel_slot_mpi mpi_slot.cpp)
  target_link_libraries(test_parallel_slot_mpi PRIVATE burden::mpi burden_project_options)
  foreach(np 1 2 3)
    add_test(NAME "test_parallel_slot_mpi: np${np}"
             COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${np} ${MPIEXEC_PREFLAGS}
                     $<TARGET_FILE:test_parallel_slot_mpi> ${MPIEXEC_POSTFLAGS})
    set_tests_properties("test_parallel_slot_mpi: np${np}" PROPERTIES LABELS mpi ENVIRONMENT "${_mpi_env}"
                         TIMEOUT 300 PROCESSORS ${np})
  endforeach()
  # Output across ranks (parallel/output.hpp): one .vtp piece per rank, the .pvtp and .pvd on
  # rank 0, the gas once, CSV rows of reductions written by rank 0, read back
  add_executable(test_parallel_output_mpi mpi_output.cpp)
  target_link_libraries(test_parallel_output_mpi PRIVATE burden::mpi burden_project_options)
  foreach(np 1 2)
    add_test(NAME "test_parallel_output_mpi: np${np}"
             COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${np} ${MPIEXEC_PREFLAGS}
                     $<TARGET_FILE:test_parallel_output_mpi> ${MPIEXEC_POSTFLAGS})
    set_tests_properties("test_parallel_output_mpi: np${np}" PROPERTIES LABELS mpi ENVIRONMENT "${_mpi_env}"
                         TIMEOUT 120 PROCESSORS ${np})
  endforeach()
  # What the ranks must agree on besides the step: auto_dt's dt, the time-step checks of added
  # particles, and a non-finite state on one rank restoring every rank to the same good state
  add_executable(test_parallel_state_mpi mpi_state.cpp)
  target_link_libraries(test_parallel_state_mpi PRIVATE burden::mpi burden_project_options)
  foreach(np 1 2)
    add_test(NAME "test_parallel_state_mpi: np${np}"
             COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${np} ${MPIEXEC_PREFLAGS}
                     $<TARGET_FILE:test_parallel_state_mpi> ${MPIEXEC_POSTFLAGS})
    set_tests_properties("test_parallel_state_mpi: np${np}" PROPERTIES LABELS mpi ENVIRONMENT "${_mpi_env}"
                         TIMEOUT 120 PROCESSORS ${np})
  endforeach()
  # The gas mesh split in bands of rows over the ranks: the SIMPLEC solve against the whole mesh's
  add_executable(test_parallel_gas_mpi mpi_gas.cpp)
  target_link_libraries(test_parallel_gas_mpi PRIVATE burden::mpi burden_project_options)
  foreach(np 1 2 3)
    add_test(NAME "test_parallel_gas_mpi: np${np}"
             COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${np} ${MPIEXEC_PREFLAGS}
                     $<TARGET_FILE:test_parallel_gas_mpi> ${MPIEXEC_POSTFLAGS})
    set_tests_properties("test_parallel_gas_mpi: np${np}" PROPERTIES LABELS mpi ENVIRONMENT "${_mpi_env}"
                         TIMEOUT 120 PROCESSORS ${np})
  endforeach()
  if(TARGET burden::openmp)  # 2 ranks x 2 threads on a 4,320-sphere bed against a threaded serial run
    add_test(NAME "test_parallel_mpi: np2 omp"
             COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 ${MPIEXEC_PREFLAGS}
                     $<TARGET_FILE:test_parallel_mpi> ${MPIEXEC_POSTFLAGS} --omp 30 2 2000)
    set_tests_properties("test_parallel_mpi: np2 omp" PROPERTIES LABELS mpi ENVIRONMENT "${_mpi_env}"
                         TIMEOUT 300 PROCESSORS 2)
  endif()
endif()
