# Packaging tests: (1) install azimuth into the build tree and build a consumer project with
# find_package(azimuth CONFIG): azimuth::azimuth without OpenMP (no -fopenmp, no OpenMP looked
# for); (2) the openmp component and azimuth::openmp; (3) the compiled component and
# azimuth::compiled; (4) build the consumer with add_subdirectory(azimuth), which must not pull in
# azimuth's tests, examples or benchmarks. Only (1) includes the umbrella header (every installed
# header compiles); the others include what their program uses (consumer/main.cpp).
set(prefix ${CMAKE_CURRENT_BINARY_DIR}/install)
add_test(NAME packaging_install
         COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${prefix})
set_tests_properties(packaging_install PROPERTIES FIXTURES_SETUP azimuth_installed)

# the license travels with the package
add_test(NAME packaging_license
         COMMAND ${CMAKE_COMMAND} -E cat ${prefix}/${CMAKE_INSTALL_DATADIR}/doc/azimuth/LICENSE)
set_tests_properties(packaging_license PROPERTIES FIXTURES_REQUIRED azimuth_installed
                     PASS_REGULAR_EXPRESSION "MIT License")

add_test(NAME packaging_find_package
         COMMAND ${CMAKE_CTEST_COMMAND}
                 --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/consumer
                                  ${CMAKE_CURRENT_BINARY_DIR}/consumer_find_package
                 --build-generator ${CMAKE_GENERATOR}
                 --build-options -DCMAKE_PREFIX_PATH=${prefix} -DCONSUMER_MODE=find_package
                                 -DCONSUMER_UMBRELLA=ON -DCMAKE_BUILD_TYPE=Release
                 --test-command consumer)
set_tests_properties(packaging_find_package PROPERTIES FIXTURES_REQUIRED azimuth_installed
                     COST 40)

if(OpenMP_CXX_FOUND)
  add_test(NAME packaging_find_package_openmp
           COMMAND ${CMAKE_CTEST_COMMAND}
                   --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/consumer
                                    ${CMAKE_CURRENT_BINARY_DIR}/consumer_find_package_openmp
                   --build-generator ${CMAKE_GENERATOR}
                   --build-options -DCMAKE_PREFIX_PATH=${prefix} -DCONSUMER_MODE=find_package
                                   -DCONSUMER_OPENMP=ON -DCMAKE_BUILD_TYPE=Release
                   --test-command consumer)
  set_tests_properties(packaging_find_package_openmp PROPERTIES FIXTURES_REQUIRED azimuth_installed)
endif()

# (3) the compiled component: azimuth::compiled, its precompiled particle kernels through the
# run-time dispatch (once with the automatic choice, once forced to the baseline)
if(azimuth_compiled_built AND azimuth_dispatch_built)
  add_test(NAME packaging_find_package_compiled
           COMMAND ${CMAKE_CTEST_COMMAND}
                   --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/consumer
                                    ${CMAKE_CURRENT_BINARY_DIR}/consumer_find_package_compiled
                   --build-generator ${CMAKE_GENERATOR}
                   --build-options -DCMAKE_PREFIX_PATH=${prefix} -DCONSUMER_MODE=find_package
                                   -DCONSUMER_COMPILED=ON -DCMAKE_BUILD_TYPE=Release
                   --test-command consumer)
  set_tests_properties(packaging_find_package_compiled PROPERTIES
                       FIXTURES_REQUIRED azimuth_installed FIXTURES_SETUP azimuth_compiled_consumer)
  add_test(NAME packaging_compiled_baseline
           COMMAND ${CMAKE_CURRENT_BINARY_DIR}/consumer_find_package_compiled/consumer baseline)
  set_tests_properties(packaging_compiled_baseline PROPERTIES
                       FIXTURES_REQUIRED azimuth_compiled_consumer
                       ENVIRONMENT AZIMUTH_VPM_ISA=baseline)
endif()

# (5) the README's header-only install command, exactly as written (no build), and a consumer of it
set(readme_prefix ${CMAKE_CURRENT_BINARY_DIR}/readme_install)
add_test(NAME packaging_readme_install
         COMMAND ${CMAKE_COMMAND} -DREADME=${PROJECT_SOURCE_DIR}/README.md
                 -DSOURCE=${PROJECT_SOURCE_DIR} -DBUILD=${CMAKE_CURRENT_BINARY_DIR}/readme_build
                 -DPREFIX=${readme_prefix} -P ${CMAKE_CURRENT_SOURCE_DIR}/readme_install.cmake)
set_tests_properties(packaging_readme_install PROPERTIES FIXTURES_SETUP azimuth_readme_installed)
add_test(NAME packaging_readme_consumer
         COMMAND ${CMAKE_CTEST_COMMAND}
                 --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/consumer
                                  ${CMAKE_CURRENT_BINARY_DIR}/consumer_readme
                 --build-generator ${CMAKE_GENERATOR}
                 --build-options -DCMAKE_PREFIX_PATH=${readme_prefix} -DCONSUMER_MODE=find_package
                                 -DCMAKE_BUILD_TYPE=Release
                 --test-command consumer)
set_tests_properties(packaging_readme_consumer PROPERTIES FIXTURES_REQUIRED azimuth_readme_installed
                     COST 20)

add_test(NAME packaging_add_subdirectory
         COMMAND ${CMAKE_CTEST_COMMAND}
                 --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/consumer
                                  ${CMAKE_CURRENT_BINARY_DIR}/consumer_add_subdirectory
                 --build-generator ${CMAKE_GENERATOR}
                 --build-options -DCONSUMER_MODE=add_subdirectory
                                 -DAZIMUTH_SOURCE=${PROJECT_SOURCE_DIR} -DCMAKE_BUILD_TYPE=Release
                 --test-command consumer)

# The installed rotor driver finds the installed data (relative to its own location): the
# installed Harris case names its airfoil table by file name only.
if(AZIMUTH_BUILD_EXAMPLES AND tomlplusplus_FOUND)
  add_test(NAME packaging_installed_rotor
           COMMAND ${prefix}/${CMAKE_INSTALL_BINDIR}/rotor
                   ${prefix}/${CMAKE_INSTALL_DATADIR}/azimuth/cases/harris_collective4.toml)
  set_tests_properties(packaging_installed_rotor PROPERTIES FIXTURES_REQUIRED azimuth_installed
    PASS_REGULAR_EXPRESSION "data directory: [^\n]*install/${CMAKE_INSTALL_DATADIR}/azimuth/data\n.*converged yes")
endif()
