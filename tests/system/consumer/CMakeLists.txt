# SPDX-License-Identifier: MIT
# A separate project that uses burden the two documented ways.
cmake_minimum_required(VERSION 3.20)
project(burden_consumer LANGUAGES CXX)
# BURDEN_CONSUMER_CORE_ONLY: against an install of the core component alone (no burden::report).
option(BURDEN_CONSUMER_CORE_ONLY "use burden::burden only" OFF)
if(BURDEN_SOURCE_DIR)
  add_subdirectory(${BURDEN_SOURCE_DIR} burden)   # extras default OFF in a subproject
elseif(BURDEN_CONSUMER_CORE_ONLY)
  find_package(burden 0.1 CONFIG REQUIRED)
  if(TARGET burden::report)
    message(FATAL_ERROR "burden::report found in a core-only install")
  endif()
else()
  find_package(burden 0.1 CONFIG REQUIRED COMPONENTS report)
endif()
add_executable(burden_consumer main.cpp)
target_link_libraries(burden_consumer PRIVATE burden::burden)
if(NOT BURDEN_CONSUMER_CORE_ONLY)  # the reporting component too: the rest bounce curve as a PNG
  target_link_libraries(burden_consumer PRIVATE burden::report)
  target_compile_definitions(burden_consumer PRIVATE BURDEN_CONSUMER_REPORT=1)
endif()
