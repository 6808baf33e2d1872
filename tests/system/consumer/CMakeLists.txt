# SPDX-License-Identifier: MIT
# A separate project that uses burden the two documented ways.
cmake_minimum_required(VERSION 3.20)
project(burden_consumer LANGUAGES CXX)
if(BURDEN_SOURCE_DIR)
  add_subdirectory(${BURDEN_SOURCE_DIR} burden)   # extras default OFF in a subproject
else()
  find_package(burden 0.1 CONFIG REQUIRED)
endif()
add_executable(burden_consumer main.cpp)
target_link_libraries(burden_consumer PRIVATE burden::burden)
