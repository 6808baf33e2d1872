# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.20)
project(burden VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Header-only C++20 CFD-DEM of dense moving beds")

# include/burden/version.hpp says the same version to the code (checkpoints record it)
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/include/burden/version.hpp _burden_version_line
     REGEX "^#define BURDEN_VERSION_STRING ")
if(NOT _burden_version_line MATCHES "\"${PROJECT_VERSION}\"")
  message(FATAL_ERROR "include/burden/version.hpp (${_burden_version_line}) differs from project(VERSION ${PROJECT_VERSION})")
endif()

# Top-level builds get the extras on by default; add_subdirectory() consumers get only the target.
set(_burden_top OFF)
if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  set(_burden_top ON)
endif()
option(BURDEN_BUILD_TESTS "Build the Catch2 test suite" ${_burden_top})
option(BURDEN_BUILD_EXAMPLES "Build the example drivers" ${_burden_top})
option(BURDEN_BUILD_BENCH "Build the Google Benchmark programs" ${_burden_top})
option(BURDEN_OPENMP "Provide burden::openmp (threaded force loops)" ON)
option(BURDEN_MPI "Provide burden::mpi (domain decomposition over MPI) when MPI is found" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES AND _burden_top)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

include(GNUInstallDirs)
add_library(burden INTERFACE)
add_library(burden::burden ALIAS burden)
target_include_directories(burden INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(burden INTERFACE cxx_std_20)
target_link_libraries(burden INTERFACE Eigen3::Eigen)

# Threaded force loops: a separate target so a serial user pulls in no OpenMP.
if(BURDEN_OPENMP)
  find_package(OpenMP COMPONENTS CXX)
  if(OpenMP_CXX_FOUND)
    add_library(burden_openmp INTERFACE)
    add_library(burden::openmp ALIAS burden_openmp)
    set_target_properties(burden_openmp PROPERTIES EXPORT_NAME openmp)
    target_link_libraries(burden_openmp INTERFACE burden OpenMP::OpenMP_CXX)
    target_compile_definitions(burden_openmp INTERFACE BURDEN_WITH_OPENMP=1)
  endif()
endif()

# Domain decomposition over MPI: a separate target, so only a user of parallel/mpi_comm.hpp pulls
# in MPI; without MPI found the rest of the build is unchanged (parallel/comm.hpp needs none).
if(BURDEN_MPI)
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    add_library(burden_mpi INTERFACE)
    add_library(burden::mpi ALIAS burden_mpi)
    set_target_properties(burden_mpi PROPERTIES EXPORT_NAME mpi)
    target_link_libraries(burden_mpi INTERFACE burden MPI::MPI_CXX)
    target_compile_definitions(burden_mpi INTERFACE BURDEN_WITH_MPI=1)
  endif()
endif()

# Reporting, apart from the simulator: the PNG encoder, drawing, plots, field maps and particle
# snapshots, and the accuracy study's generated table with the error estimates and the settings
# budget read from it (include/burden/report/). burden::burden needs none of it and installs none
# of it; the examples, the benchmarks and the tests link this. zlib, where found, makes the PNGs
# several times smaller (without it they are stored uncompressed).
add_library(burden_report INTERFACE)
add_library(burden::report ALIAS burden_report)
set_target_properties(burden_report PROPERTIES EXPORT_NAME report)
target_link_libraries(burden_report INTERFACE burden)
find_package(ZLIB QUIET)
set(BURDEN_REPORT_ZLIB OFF)
if(ZLIB_FOUND)
  set(BURDEN_REPORT_ZLIB ON)
  target_link_libraries(burden_report INTERFACE ZLIB::ZLIB)
  target_compile_definitions(burden_report INTERFACE BURDEN_WITH_ZLIB=1)
endif()

# Warnings and tuning for our own targets only (never pushed onto consumers). burden never reads
# errno after a math function; -fno-math-errno lets the compiler drop the check around every sqrt
# of the contact kernels (7 % fewer instructions per step). Consumers may add it too.
add_library(burden_project_options INTERFACE)
target_compile_options(burden_project_options INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -fno-math-errno>)

if(BURDEN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BURDEN_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(BURDEN_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# ---- install / package config ----
include(CMakePackageConfigHelpers)
# Two components: core (the simulator: burden::burden, ::openmp, ::mpi) and report
# (burden::report); `cmake --install <build> --component core` installs no plotting.
install(DIRECTORY include/burden DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT core
        PATTERN report EXCLUDE)
install(DIRECTORY include/burden/report DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/burden COMPONENT report)
set(_burden_targets burden)
if(TARGET burden_openmp)
  list(APPEND _burden_targets burden_openmp)
endif()
if(TARGET burden_mpi)
  list(APPEND _burden_targets burden_mpi)
endif()
install(TARGETS ${_burden_targets} EXPORT burdenTargets COMPONENT core)
install(EXPORT burdenTargets NAMESPACE burden:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/burden COMPONENT core)
install(TARGETS burden_report EXPORT burdenReportTargets COMPONENT report)
install(EXPORT burdenReportTargets NAMESPACE burden:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/burden
        COMPONENT report)
configure_package_config_file(cmake/burdenConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/burdenConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/burden)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/burdenConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/burdenConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/burdenConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/burden COMPONENT core)
