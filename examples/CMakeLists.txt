# SPDX-License-Identifier: MIT
# Example drivers: small mains with a command-line interface (CLI11), writing VTK, CSV and PNG.
find_package(CLI11 CONFIG QUIET)

function(burden_example name)
  add_executable(${name} ${ARGN} $<TARGET_OBJECTS:burden_build_id>)
  target_link_libraries(${name} PRIVATE burden::burden burden::report burden_project_options)
  if(TARGET burden::openmp)
    target_link_libraries(${name} PRIVATE burden::openmp)
  endif()
  if(TARGET CLI11::CLI11)
    target_link_libraries(${name} PRIVATE CLI11::CLI11)
  endif()
endfunction()

if(NOT TARGET CLI11::CLI11)
  message(WARNING "CLI11 not found (Debian: libcli11-dev): the examples are not built")
  return()
endif()
# The build the examples' checkpoints name (io::set_build_id, "git <describe>"): looked up at
# every build, its source rewritten only when it changes (then one small file compiles and the
# examples relink; nothing else does).
set(_build_id_cpp ${CMAKE_CURRENT_BINARY_DIR}/burden_build_id.cpp)
add_custom_target(burden_build_id_source
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${_build_id_cpp} -P ${PROJECT_SOURCE_DIR}/cmake/build_id.cmake
  BYPRODUCTS ${_build_id_cpp}
  COMMENT "burden build id")
add_library(burden_build_id OBJECT ${_build_id_cpp})
add_dependencies(burden_build_id burden_build_id_source)
target_link_libraries(burden_build_id PRIVATE burden::burden)

burden_example(rs_slot rs_slot.cpp)
burden_example(discharge_rate discharge_rate.cpp)
burden_example(burden_distribution burden_distribution.cpp)
burden_example(thesis_comparison thesis_comparison.cpp)
burden_example(recurrence_error recurrence_error.cpp)
burden_example(sticking sticking.cpp)
if(TARGET burden::mpi)  # the slot study on MPI ranks (mpirun -np N rs_slot_ranks ...)
  burden_example(rs_slot_ranks rs_slot_ranks.cpp)
  target_link_libraries(rs_slot_ranks PRIVATE burden::mpi)
endif()

# CI: each example with --preset tiny into a fresh folder, then check_example_outputs on what it
# wrote (outputs exist and parse, discharge against the set rate, particle count conserved, the
# heat examples' energy ledger). One thread each: the tiny scenes stay below the threaded paths'
# 2048 particles, and ctest runs two at once on two cores. Labels "example;slow": the release
# test preset runs them, the asan preset (which excludes "long|slow") skips them.
if(BURDEN_BUILD_TESTS)
  # the drivers' checkpoints of every earlier layout, migrated (tests/io/checkpoints/)
  find_package(Catch2 2 REQUIRED)  # its target is tests/'s, folder-scoped
  burden_test(test_slot_checkpoints SOURCES test_slot_checkpoints.cpp REPORT)
  target_link_libraries(test_slot_checkpoints PRIVATE CLI11::CLI11)
  target_compile_definitions(test_slot_checkpoints PRIVATE
    BURDEN_CHECKPOINT_FIXTURES="${PROJECT_SOURCE_DIR}/tests/io/checkpoints")
  burden_test(test_heat_checkpoints SOURCES test_heat_checkpoints.cpp REPORT)
  target_link_libraries(test_heat_checkpoints PRIVATE CLI11::CLI11)
  target_compile_definitions(test_heat_checkpoints PRIVATE
    BURDEN_CHECKPOINT_FIXTURES="${PROJECT_SOURCE_DIR}/tests/io/checkpoints")
  add_executable(check_example_outputs check_example_outputs.cpp)
  target_link_libraries(check_example_outputs PRIVATE burden::burden burden_project_options)
  # burden_example_test(<example> ARGS <example args...> CHECKS <checker args...>)
  function(burden_example_test name)
    cmake_parse_arguments(T "" "" "ARGS;CHECKS" ${ARGN})
    string(REPLACE ";" "|" _args "--preset;tiny;--threads;1;--progress-seconds;30;${T_ARGS}")
    string(REPLACE ";" "|" _checks "${T_CHECKS}")
    add_test(NAME "example: ${name} tiny"
             COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:${name}> -DCHECK=$<TARGET_FILE:check_example_outputs>
                     -DOUT=${CMAKE_CURRENT_BINARY_DIR}/example_tests/${name} "-DARGS=${_args}" "-DCHECKS=${_checks}"
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/run_example_test.cmake)
    set_tests_properties("example: ${name} tiny" PROPERTIES LABELS "example;slow" TIMEOUT 300
                         FIXTURES_SETUP "example_${name}")
  endfunction()

  burden_example_test(rs_slot CHECKS
    --csv history.csv time_s,particles,kinetic_energy_J,discharged_mass_kg,set_mass_kg,gas_inlet_kg_s
    --csv fields.csv window_end_s,x_m,y_m,solid_fraction,mean_count
    --csv fields_at_0.2s.csv window_end_s,x_m,y_m,solid_fraction,mean_count,zone
    --csv fields_at_0.5s.csv window_end_s,x_m,y_m,solid_fraction,mean_count,zone
    --csv residence.csv id,entered_s,left_s,residence_s,initial_fill --png residence_times.png
    --csv tracers.csv time_s,discharge_s,marked,left,still,still_share,left_share
    --csv tracer_map.csv x_lo_m,x_hi_m,y_lo_m,y_hi_m,marked,left,still --png tracers_*.png --tracers
    --png particles_at_*.png --png flow_zones_at_*.png --vtk particles_at_*.vtp --vtk solid_fields_at_*.vti
    --png particles_*.png --png solid_fraction_*.png --png flow_zones_*.png --png gas_velocity_*.png
    --vtk particles_*.vtp --vtk gas_*.vti --vtk walls.vtp --pvd particles.pvd --pvd gas.pvd
    --summary summary.csv)
  set(_heat_checks
    --csv curves.csv time_s,time_since_gas_s,mean_T_K,her_convection_W,her_total_W
    --png bed_temperature.png --png porosity*.png --png her_shares*.png --png temperature_end.png --png settled*.png
    --summary summary.csv --energy)
  burden_example_test(discharge_rate CHECKS ${_heat_checks}
    --csv rate_4.518/history.csv time_s,mean_T_K,discharged_mass_kg,set_mass_kg,her_convection_W
    --csv rate_4.518/porosity.csv x_m,y_m,solid_fraction
    --csv rate_4.518/discharged_particles.csv id,initial_fill,residence_s,T_discharge_K,T_max_K,above_373.15K_s
    --png rate_4.518/discharged_particles.png
    --png rate_4.518/temperature_*.png --vtk rate_4.518/particles_*.vtp --vtk rate_4.518/gas_*.vti
    --pvd rate_4.518/particles.pvd --pvd rate_4.518/gas.pvd)
  burden_example_test(burden_distribution CHECKS ${_heat_checks} --png burden_end.png --png temperature_regions.png
    --csv central_rate_18.07/history.csv time_s,mean_T_K,centre_T_K,outer_T_K,discharged_mass_kg
    --csv uniform_rate_18.07/history.csv time_s,mean_T_K,centre_T_K,outer_T_K,discharged_mass_kg
    --pvd central_rate_18.07/particles.pvd --pvd uniform_rate_18.07/gas.pvd)
  burden_example_test(sticking CHECKS --summary summary.csv --energy --png sticking.png --png sticking_flow.png
    --csv bonds_rate_4.518/sticking.csv time_s,stuck_contacts,clusters,largest_cluster,particles_in_clusters,max_T_K
    --csv bonds_rate_4.518/sticking_profile.csv y_lo_m,particles,stuck_contacts,particles_in_clusters
    --csv no_bonds_rate_4.518/flow_zones.csv x_m,y_m --csv bonds_rate_4.518/discharged_particles.csv id,T_max_K)
  # --method recurrence on the same scene: the full model to a 0.2 s recording, the replay to the end;
  # recurrence_error then reads it beside the full run above
  add_test(NAME "example: discharge_rate tiny recurrence"
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:discharge_rate> -DCHECK=$<TARGET_FILE:check_example_outputs>
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/example_tests/discharge_rate_recurrence
                   "-DARGS=--preset|tiny|--threads|1|--progress-seconds|30|--method|recurrence|--record-start|0.1|--record-length|0.2|--frame-interval|0.1|--refine|2"
                   "-DCHECKS=--csv|curves.csv|time_s,time_since_gas_s,mean_T_K,her_convection_W,her_total_W|--summary|summary.csv|--csv|rate_4.518/history.csv|time_s,mean_T_K,discharged_mass_kg,set_mass_kg,her_convection_W|--csv|rate_4.518/replay.csv|record_from_s,record_to_s,frames,frame_bytes,replay_wall_s,energy_residual_J|--csv|rate_4.518/replay_temperature.csv|x_m,y_m,T_K,solid_mass_kg,window_T_K|--png|rate_4.518/replay_temperature.png|--vtk|rate_4.518/replay_temperature.vti|--png|bed_temperature.png"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_example_test.cmake)
  set_tests_properties("example: discharge_rate tiny recurrence" PROPERTIES LABELS "example;slow" TIMEOUT 300
                       FIXTURES_SETUP "example_discharge_rate_recurrence")
  add_test(NAME "example: recurrence_error on the tiny outputs"
           COMMAND recurrence_error --full ${CMAKE_CURRENT_BINARY_DIR}/example_tests/discharge_rate/rate_4.518
                   --replay replay=${CMAKE_CURRENT_BINARY_DIR}/example_tests/discharge_rate_recurrence/rate_4.518
                   --window 0.2 --out ${CMAKE_CURRENT_BINARY_DIR}/example_tests/recurrence_error)
  set_tests_properties("example: recurrence_error on the tiny outputs" PROPERTIES LABELS "example;slow" TIMEOUT 120
                       FIXTURES_REQUIRED "example_discharge_rate;example_discharge_rate_recurrence"
                       PASS_REGULAR_EXPRESSION "replay: steady [-0-9.na]+ C \\([-0-9.ena]+ K\\), curve max [0-9.e-]+ K, field L2 [0-9.e-]+ over [1-9][0-9]* cells")
  if(TARGET rs_slot_ranks)  # on 2 ranks (label mpi too: the asan preset skips it)
    string(REPLACE ";" "|" _launch "${MPIEXEC_EXECUTABLE};${MPIEXEC_NUMPROC_FLAG};2;${MPIEXEC_PREFLAGS}")
    add_test(NAME "example: rs_slot_ranks tiny on 2 ranks"
             COMMAND ${CMAKE_COMMAND} "-DLAUNCH=${_launch}" -DEXE=$<TARGET_FILE:rs_slot_ranks>
                     -DCHECK=$<TARGET_FILE:check_example_outputs> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/example_tests/rs_slot_ranks
                     "-DARGS=--preset|tiny|--threads|1"
                     "-DCHECKS=--csv|totals.csv|time_s,particles,mass_kg,discharged_mass_kg,imbalance|--csv|fields.csv|window_end_s,x_m,y_m,solid_fraction,mean_count|--csv|fields_at_0.5s.csv|window_end_s,x_m,y_m,solid_fraction,mean_count,zone|--png|flow_zones_at_*.png|--png|flow_zones_*.png|--png|solid_fraction_*.png|--csv|residence.csv|id,entered_s,left_s,residence_s,initial_fill|--png|residence_times.png|--csv|tracers.csv|time_s,marked,left,still|--png|tracers_*.png|--tracers|--pvd|particles.pvd|--pvd|gas.pvd|--summary|summary.csv"
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/run_example_test.cmake)
    set_tests_properties("example: rs_slot_ranks tiny on 2 ranks" PROPERTIES LABELS "example;slow;mpi" TIMEOUT 300 PROCESSORS 2
      ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1;OMPI_MCA_mpi_yield_when_idle=1")
  endif()
  # the comparison's measures run on what the three tiny examples wrote
  set(_ex ${CMAKE_CURRENT_BINARY_DIR}/example_tests)
  add_test(NAME "example: thesis_comparison on the tiny outputs"
           COMMAND thesis_comparison --slot ${_ex}/rs_slot=tiny --slot ${_ex}/rs_slot=again --ch5 ${_ex}/discharge_rate
                   --ch6 ${_ex}/burden_distribution --last-windows 1 --out ${_ex}/thesis_comparison)
  # a run against itself: no difference, the gas field's shape measured (not nan) from its gas file
  set_tests_properties("example: thesis_comparison on the tiny outputs" PROPERTIES LABELS "example;slow" TIMEOUT 120
                       FIXTURES_REQUIRED "example_rs_slot;example_discharge_rate;example_burden_distribution"
                       PASS_REGULAR_EXPRESSION "\\| again \\| 0 \\| 0 \\| 100\\.0 % \\| [^|]+ \\| 0 / 0 \\|")

  # The redesign's check (issue 24): each tiny run writes what the build before it wrote, every CSV
  # cell and .pvd byte the same (tolerance 0). A change that alters the arithmetic on purpose
  # writes new files into golden/ (golden/README.md says how) and says so in its commit.
  foreach(name rs_slot discharge_rate burden_distribution sticking)
    add_test(NAME "example: ${name} tiny writes what golden/ holds"
             COMMAND check_example_outputs ${_ex}/${name} --close-to ${CMAKE_CURRENT_SOURCE_DIR}/golden/${name} 0)
    set_tests_properties("example: ${name} tiny writes what golden/ holds" PROPERTIES LABELS "example;slow" TIMEOUT 60
                         FIXTURES_REQUIRED "example_${name}")
  endforeach()

  # Every numeric option of every driver through its boundaries and past them, with --check-options
  # (parse, check, print the settings; no run): each value past a boundary refused by the option's
  # name, each on one accepted and used (check_options.cmake reads options/*.cases). Seconds.
  set(_cases ${CMAKE_CURRENT_SOURCE_DIR}/options)
  # burden_options_test(<driver> <cases files, '|' separated> [-D... for check_options.cmake])
  function(burden_options_test name cases)
    add_test(NAME "example: ${name} options" COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:${name}> "-DCASES=${cases}"
             ${ARGN} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_options.cmake)
    set_tests_properties("example: ${name} options" PROPERTIES LABELS "example" TIMEOUT 120)
  endfunction()
  burden_options_test(rs_slot "${_cases}/rs_slot.cases" "-DPREFIX=--preset|tiny")
  burden_options_test(discharge_rate "${_cases}/heat.cases" "-DPREFIX=--preset|tiny")
  burden_options_test(burden_distribution "${_cases}/heat.cases|${_cases}/burden_distribution.cases" "-DPREFIX=--preset|tiny")
  burden_options_test(sticking "${_cases}/heat.cases|${_cases}/sticking.cases" "-DPREFIX=--preset|tiny")
  burden_options_test(thesis_comparison "${_cases}/thesis_comparison.cases")
  if(TARGET rs_slot_ranks)  # on one rank: the options are rs_slot's, through its own main
    string(REPLACE ";" "|" _launch_one "${MPIEXEC_EXECUTABLE};${MPIEXEC_NUMPROC_FLAG};1;${MPIEXEC_PREFLAGS}")
    burden_options_test(rs_slot_ranks "${_cases}/rs_slot_ranks.cases" "-DPREFIX=--preset|tiny" "-DLAUNCH=${_launch_one}")
    set_tests_properties("example: rs_slot_ranks options" PROPERTIES LABELS "example;mpi"
      ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1;OMPI_MCA_mpi_yield_when_idle=1")
  endif()

  # The thesis presets are too long for CI; their scenes are built and poured here (a second each,
  # a dozen steps): the ch. 6 central-coal pour once did not fit its domain, found only by a long run.
  foreach(name rs_slot discharge_rate burden_distribution)
    set(_short --settle-time 0 --end-time 0.001)
    if(name STREQUAL "rs_slot")
      set(_short --settle-time 0 --discharge-time 0.001)
    endif()
    add_test(NAME "example: ${name} thesis preset pours"
             COMMAND ${name} --preset thesis ${_short} --threads 1 --progress-seconds 1000
                     --out ${CMAKE_CURRENT_BINARY_DIR}/example_tests/${name}_thesis_pour)
    set_tests_properties("example: ${name} thesis preset pours" PROPERTIES LABELS "example" TIMEOUT 120)
  endforeach()

  # Restarts: each example with checkpoints every 2000 steps, then again from its last one; every
  # output file must come out the same (run_restart_test.cmake).
  foreach(name rs_slot discharge_rate burden_distribution)
    set(_args "--preset|tiny|--threads|1|--progress-seconds|30|--checkpoint-every|2000steps")
    if(NOT name STREQUAL "rs_slot")
      set(_args "${_args}|--rates|4.518,5.0")
    endif()
    set(_extend "")
    if(name STREQUAL "rs_slot")  # --discharge-time may grow on restart
      set(_extend "--discharge-time|0.3")
    endif()
    add_test(NAME "example: ${name} tiny restart"
             COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:${name}> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/example_tests/${name}_restart
                     "-DARGS=${_args}" "-DEXTEND=${_extend}" -P ${CMAKE_CURRENT_SOURCE_DIR}/run_restart_test.cmake)
    set_tests_properties("example: ${name} tiny restart" PROPERTIES LABELS "example;slow" TIMEOUT 300)
  endforeach()
  # the spring-dashpot rolling law keeps a torque per contact: its checkpoint must restart the same
  add_test(NAME "example: rs_slot tiny restart, epsd rolling"
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rs_slot> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/example_tests/rs_slot_epsd_restart
                   "-DARGS=--preset|tiny|--threads|1|--progress-seconds|30|--checkpoint-every|2000steps|--rolling-law|epsd"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_restart_test.cmake)
  set_tests_properties("example: rs_slot tiny restart, epsd rolling" PROPERTIES LABELS "example;slow" TIMEOUT 300)
  add_test(NAME "example: rs_slot refuses an unknown rolling law"
           COMMAND rs_slot --preset tiny --rolling-law spring --out ${CMAKE_CURRENT_BINARY_DIR}/example_tests/rs_slot_bad_law)
  set_tests_properties("example: rs_slot refuses an unknown rolling law" PROPERTIES LABELS "example" TIMEOUT 60
                       PASS_REGULAR_EXPRESSION "parameter 'rolling-law' = 'spring' is not known; allowed: constant, epsd")
  # checkpoints kept from older builds (tests/io/checkpoints/README.md), restarted by this build:
  # the files those builds' uninterrupted runs wrote come out again (run_migration_test.cmake), to
  # round-off: since the vector force loop (issue 21) each particle's contacts are summed in
  # another order than those builds summed them (the last digits differ; rs_slot's of ff1962c
  # agrees to 1e-12 of each column's largest value)
  set(_close "-DCHECK=$<TARGET_FILE:check_example_outputs>|1e-9")
  set(_fixtures ${PROJECT_SOURCE_DIR}/tests/io/checkpoints)
  # --legacy-kinematics: those builds' contact kinematics (dde0cf1 changed the lever arms and the
  # normal damping), so that what is compared is the migration, not that change
  set(_tiny "--preset|tiny|--threads|1|--progress-seconds|100|--legacy-kinematics")
  foreach(build ababfff 9517738 6038c78 1d323ed 80b1131 ff1962c)
    set(_migrated ON)
    if(build STREQUAL "ff1962c")  # the shared sections: read as they are
      set(_migrated OFF)
    endif()
    set(_only "")
    if(build STREQUAL "ababfff")  # before --snapshot-times: this build adds the 0.5 s snapshot to the .pvd
      set(_only "history.csv|fields.csv|summary.csv")
    endif()
    add_test(NAME "example: rs_slot restarts the checkpoint of ${build}"
             COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rs_slot> -DFIXTURE=${_fixtures}/rs_slot_${build}
                     -DOUT=${CMAKE_CURRENT_BINARY_DIR}/example_tests/migration_rs_slot_${build} -DNAME=rs_slot_out
                     "-DARGS=${_tiny}" -DMIGRATED=${_migrated} "-DONLY=${_only}" "${_close}"
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/run_migration_test.cmake)
    set_tests_properties("example: rs_slot restarts the checkpoint of ${build}" PROPERTIES LABELS "example;slow"
                         TIMEOUT 300)
  endforeach()
  # discharge_rate's of 9517738 (before the options record), taken while the bed settled: the
  # settling and the hot discharge after it amplify the round-off of the other sum order to 2e-5 of
  # a column's largest value by the run's end (curves.csv), so 1e-4; a state lost in the
  # migration differs by far more. gas_outlet_T_K is left out: at the gas's first step it is the
  # enthalpy over a round-off-sized outflow (298.13 K in that build, 0 where the flow comes out <= 0)
  add_test(NAME "example: discharge_rate restarts the checkpoint of 9517738"
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:discharge_rate> -DFIXTURE=${_fixtures}/discharge_rate_9517738
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/example_tests/migration_discharge_rate_9517738
                   -DNAME=discharge_rate_out "-DARGS=${_tiny}|--rates|4.518" -DMIGRATED=OFF
                   "-DCHECK=$<TARGET_FILE:check_example_outputs>|1e-4|gas_outlet_T_K"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_migration_test.cmake)
  set_tests_properties("example: discharge_rate restarts the checkpoint of 9517738" PROPERTIES
                       LABELS "example;slow" TIMEOUT 300)
  # rs_slot_ranks' of 80b1131 taken over by rs_slot: the files both write, to round-off
  add_test(NAME "example: rs_slot takes over rs_slot_ranks' checkpoint of 80b1131"
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rs_slot> -DFIXTURE=${_fixtures}/rs_slot_ranks_80b1131
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/example_tests/migration_ranks_80b1131_serial -DNAME=rs_slot_ranks_out
                   "-DARGS=${_tiny}" -DMIGRATED=ON "-DCHECK=$<TARGET_FILE:check_example_outputs>|1e-9"
                   "-DONLY=fields.csv|fields_at_*.csv|residence.csv|tracers.csv|tracer_map.csv"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_migration_test.cmake)
  set_tests_properties("example: rs_slot takes over rs_slot_ranks' checkpoint of 80b1131" PROPERTIES
                       LABELS "example;slow" TIMEOUT 300)
  # rs_slot_ranks on 2 ranks, then from its checkpoint again on 2 and on 1: the same to round-off, not
  # bit for bit (docs/scaling.md), but for the load imbalance (the balancer's turns follow the
  # list rebuilds, which a restart moves)
  if(TARGET rs_slot_ranks)
    string(REPLACE ";" "|" _launch1 "${MPIEXEC_EXECUTABLE};${MPIEXEC_NUMPROC_FLAG};1;${MPIEXEC_PREFLAGS}")
    add_test(NAME "example: rs_slot_ranks tiny restart on 2 and 1 ranks"
             COMMAND ${CMAKE_COMMAND} "-DLAUNCH=${_launch}" "-DLAUNCH_OTHER=${_launch1}" -DEXE=$<TARGET_FILE:rs_slot_ranks>
                     "-DCLOSE=$<TARGET_FILE:check_example_outputs>|1e-9|imbalance"
                     -DOUT=${CMAKE_CURRENT_BINARY_DIR}/example_tests/rs_slot_ranks_restart
                     "-DARGS=--preset|tiny|--threads|1|--progress-seconds|30|--checkpoint-every|2000steps"
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/run_restart_test.cmake)
    set_tests_properties("example: rs_slot_ranks tiny restart on 2 and 1 ranks" PROPERTIES LABELS "example;slow;mpi"
      TIMEOUT 300 PROCESSORS 2
      ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1;OMPI_MCA_mpi_yield_when_idle=1")
    # rs_slot_ranks' checkpoints kept from older builds, restarted on 2 ranks (to round-off, as any
    # restart on ranks)
    foreach(build 03a452a 80b1131)
      add_test(NAME "example: rs_slot_ranks restarts the checkpoint of ${build} on 2 ranks"
               COMMAND ${CMAKE_COMMAND} "-DLAUNCH=${_launch}" -DEXE=$<TARGET_FILE:rs_slot_ranks>
                       -DFIXTURE=${_fixtures}/rs_slot_ranks_${build}
                       -DOUT=${CMAKE_CURRENT_BINARY_DIR}/example_tests/migration_rs_slot_ranks_${build}
                       -DNAME=rs_slot_ranks_out "-DARGS=${_tiny}" -DMIGRATED=ON
                       "-DCHECK=$<TARGET_FILE:check_example_outputs>|1e-9|imbalance"
                       -P ${CMAKE_CURRENT_SOURCE_DIR}/run_migration_test.cmake)
      set_tests_properties("example: rs_slot_ranks restarts the checkpoint of ${build} on 2 ranks" PROPERTIES
        LABELS "example;slow;mpi" TIMEOUT 300 PROCESSORS 2
        ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1;OMPI_MCA_mpi_yield_when_idle=1")
    endforeach()
    # a run handed between the drivers: rs_slot's checkpoint taken over by rs_slot_ranks on 2 ranks,
    # and back; what both write must agree with the uninterrupted run (run_handover_test.cmake)
    set(_common "fields.csv|fields_at_*.csv|residence.csv|tracers.csv|tracer_map.csv")
    set(_hand "--preset|tiny|--threads|1|--progress-seconds|30|--checkpoint-every|2000steps")
    foreach(dir serial_to_ranks ranks_to_serial serial_to_ranks_epsd)
      set(_args_dir "${_hand}")
      if(dir STREQUAL "serial_to_ranks_epsd")  # the rolling springs' torques cross the ranks too
        set(_args_dir "${_hand}|--rolling-law|epsd")
      endif()
      if(dir MATCHES "^serial_to_ranks")
        set(_first rs_slot)
        set(_second rs_slot_ranks)
        set(_l1 "")
        set(_l2 "${_launch}")
        set(_name "example: rs_slot tiny taken over by rs_slot_ranks on 2 ranks")
        if(dir STREQUAL "serial_to_ranks_epsd")
          set(_name "${_name}, epsd rolling")
        endif()
      else()
        set(_first rs_slot_ranks)
        set(_second rs_slot)
        set(_l1 "${_launch}")
        set(_l2 "")
        set(_name "example: rs_slot_ranks tiny on 2 ranks taken over by rs_slot")
      endif()
      add_test(NAME "${_name}"
               COMMAND ${CMAKE_COMMAND} "-DLAUNCH=${_l1}" "-DLAUNCH_OTHER=${_l2}" -DEXE=$<TARGET_FILE:${_first}>
                       -DEXE_OTHER=$<TARGET_FILE:${_second}> -DCHECK=$<TARGET_FILE:check_example_outputs> -DREL=1e-9
                       -DOUT=${CMAKE_CURRENT_BINARY_DIR}/example_tests/handover_${dir} "-DARGS=${_args_dir}"
                       "-DCOMMON=${_common}" -P ${CMAKE_CURRENT_SOURCE_DIR}/run_handover_test.cmake)
      set_tests_properties("${_name}" PROPERTIES LABELS "example;slow;mpi" TIMEOUT 300 PROCESSORS 2
        ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1;OMPI_MCA_mpi_yield_when_idle=1")
    endforeach()
  endif()
endif()
