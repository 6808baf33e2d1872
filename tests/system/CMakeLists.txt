# SPDX-License-Identifier: MIT
# The package as a user sees it: install burden into a scratch prefix, then configure, build and
# run a separate consumer project against the installed config (find_package(burden CONFIG)),
# and another that pulls burden in with add_subdirectory().
set(_prefix ${CMAKE_CURRENT_BINARY_DIR}/install-prefix)
set(_gen "${CMAKE_GENERATOR}")
add_test(NAME package.install
  COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${_prefix})
add_test(NAME package.find_package_consumer
  COMMAND ${CMAKE_COMMAND} -E env CMAKE_PREFIX_PATH=${_prefix}
          ${CMAKE_CTEST_COMMAND} --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/consumer
          ${CMAKE_CURRENT_BINARY_DIR}/consumer-installed --build-generator ${_gen}
          --build-options -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${_prefix}
          --test-command burden_consumer)
set_tests_properties(package.find_package_consumer PROPERTIES DEPENDS package.install LABELS "unit;package")
set_tests_properties(package.install PROPERTIES LABELS "unit;package" FIXTURES_SETUP burden_installed)
set_tests_properties(package.find_package_consumer PROPERTIES FIXTURES_REQUIRED burden_installed)
add_test(NAME package.add_subdirectory_consumer
  COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/consumer
          ${CMAKE_CURRENT_BINARY_DIR}/consumer-subdir --build-generator ${_gen}
          --build-options -DCMAKE_BUILD_TYPE=Release -DBURDEN_SOURCE_DIR=${PROJECT_SOURCE_DIR}
          --test-command burden_consumer)
set_tests_properties(package.add_subdirectory_consumer PROPERTIES LABELS "unit;package")
# The simulator's component alone installs no reporting (plots, PNGs, the accuracy table), and a
# consumer of burden::burden builds and runs against it.
set(_core_prefix ${CMAKE_CURRENT_BINARY_DIR}/install-core)
add_test(NAME package.install_core_only
  COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DPREFIX=${_core_prefix}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/install_core_only.cmake)
set_tests_properties(package.install_core_only PROPERTIES LABELS "unit;package" FIXTURES_SETUP burden_core_installed)
add_test(NAME package.core_only_consumer
  COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/consumer
          ${CMAKE_CURRENT_BINARY_DIR}/consumer-core --build-generator ${_gen}
          --build-options -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${_core_prefix} -DBURDEN_CONSUMER_CORE_ONLY=ON
          --test-command burden_consumer)
set_tests_properties(package.core_only_consumer PROPERTIES LABELS "unit;package" FIXTURES_REQUIRED burden_core_installed)
