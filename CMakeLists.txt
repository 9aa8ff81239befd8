cmake_minimum_required(VERSION 3.25)
project(azimuth VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Header-only C++20 template library for rotor aeromechanics")

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

option(AZIMUTH_BUILD_TESTS "Build the Catch2 tests" ${PROJECT_IS_TOP_LEVEL})
option(AZIMUTH_BUILD_EXAMPLES "Build the example drivers" ${PROJECT_IS_TOP_LEVEL})
option(AZIMUTH_BUILD_BENCH "Build the Google Benchmark micro-benchmarks" OFF)
option(AZIMUTH_BUILD_FUZZ "Build the fuzz targets of the readers (fuzz/, ctest label fuzz)" OFF)
option(AZIMUTH_WERROR "Treat warnings as errors in azimuth's own targets" OFF)
option(AZIMUTH_NATIVE "Compile examples and benchmarks with -march=native (scripts/test and \
scripts/demo turn it on; the library target never carries -march)" OFF)
# scripts/test builds the benchmarks native (the figures in docs/ come from them) but the drivers
# not (their smoke tests do not need it): one Hodges-beam library then serves tests and drivers.
option(AZIMUTH_NATIVE_EXAMPLES "With AZIMUTH_NATIVE: the example drivers -march=native too" ON)
option(AZIMUTH_SMOKE_EXAMPLES "Build the example drivers at -O1, for their smoke tests only \
(scripts/test; scripts/demo builds them at -O3)" OFF)

# --- dependencies (Debian 12 packages) ---------------------------------------------------------
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(xtl REQUIRED)
find_package(xsimd REQUIRED)
find_package(OpenMP COMPONENTS CXX)
# Optional: toml++ (libtomlplusplus-dev) for case files. The library does not link it: a program
# that includes azimuth/io/rotor_case_reader.hpp or azimuth/io/beam_case.hpp links
# tomlplusplus::tomlplusplus itself (the rotor and beam drivers and their tests do; they are
# skipped without it).
find_package(tomlplusplus QUIET)

# --- the library: one INTERFACE target, serial; threads are opt-in -----------------------------
add_library(azimuth INTERFACE)
add_library(azimuth::azimuth ALIAS azimuth)
target_compile_features(azimuth INTERFACE cxx_std_20)
target_include_directories(azimuth INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(azimuth INTERFACE Eigen3::Eigen Boost::headers xsimd)

# azimuth::openmp = azimuth::azimuth + OpenMP (the particle kernels' threads, guarded by _OPENMP
# in the headers). Installed: find_package(azimuth CONFIG REQUIRED COMPONENTS openmp). Without
# OpenMP on the build machine it is azimuth::azimuth alone (serial).
add_library(azimuth_openmp INTERFACE)
add_library(azimuth::openmp ALIAS azimuth_openmp)
set_target_properties(azimuth_openmp PROPERTIES EXPORT_NAME openmp)
target_link_libraries(azimuth_openmp INTERFACE azimuth)
if(OpenMP_CXX_FOUND)
  target_link_libraries(azimuth_openmp INTERFACE OpenMP::OpenMP_CXX)
endif()

# --- warnings for our own targets (not exported) -----------------------------------------------
add_library(azimuth_warnings INTERFACE)
target_compile_options(azimuth_warnings INTERFACE -Wall -Wextra -Wpedantic
                       $<$<BOOL:${AZIMUTH_WERROR}>:-Werror>)
add_library(azimuth_native INTERFACE)
if(AZIMUTH_NATIVE)
  target_compile_options(azimuth_native INTERFACE -march=native)
endif()
add_library(azimuth_native_examples INTERFACE)  # what the drivers take
if(AZIMUTH_NATIVE AND AZIMUTH_NATIVE_EXAMPLES)
  target_link_libraries(azimuth_native_examples INTERFACE azimuth_native)
endif()

# --- what the tests, drivers and benchmarks share (validation cases such as the Harris rotor);
# not part of the installed library.
add_library(azimuth_examples_common INTERFACE)
target_include_directories(azimuth_examples_common INTERFACE ${PROJECT_SOURCE_DIR}/examples/common)
target_link_libraries(azimuth_examples_common INTERFACE azimuth::azimuth)

# --- the Hodges beam compiled once, for our own tests and drivers (not installed) ---------------
# The library stays header-only; this target builds the beam's non-template functions in a few
# translation units (src/beam/) and makes its users see declarations only
# (AZIMUTH_BEAM_SEPARATE_COMPILATION, include/azimuth/blade/hodges_beam/detail/config.hpp), so a
# test that includes the beam does not compile its kernels, sparse LU and eigensolvers again.
if(AZIMUTH_BUILD_TESTS OR AZIMUTH_BUILD_EXAMPLES)
  set(azimuth_beam_sources src/beam/model.cpp src/beam/line.cpp src/beam/kernels.cpp
                           src/beam/assembly.cpp src/beam/lu.cpp src/beam/solve.cpp
                           src/beam/modal.cpp src/beam/modal_dense.cpp src/beam/modal_arnoldi.cpp
                           src/beam/modal_eigen.cpp)
  if(TARGET tomlplusplus::tomlplusplus)
    list(APPEND azimuth_beam_sources src/beam/beam_case.cpp)
  endif()
  # azimuth::beam for the tests (no -march); azimuth::beam_native for the drivers under
  # AZIMUTH_NATIVE: Eigen's fixed-size types must be laid out alike in the library and its users.
  set(azimuth_beam_variants azimuth_beam)
  if(AZIMUTH_NATIVE AND AZIMUTH_NATIVE_EXAMPLES AND AZIMUTH_BUILD_EXAMPLES)
    list(APPEND azimuth_beam_variants azimuth_beam_native)
  endif()
  foreach(lib IN LISTS azimuth_beam_variants)
    add_library(${lib} STATIC ${azimuth_beam_sources})
    target_link_libraries(${lib} PUBLIC azimuth::azimuth PRIVATE azimuth_warnings)
    if(TARGET tomlplusplus::tomlplusplus)
      target_link_libraries(${lib} PUBLIC tomlplusplus::tomlplusplus)
    endif()
    target_compile_definitions(${lib} PUBLIC AZIMUTH_BEAM_SEPARATE_COMPILATION)
  endforeach()
  # Eigen's dense EigenSolver alone is 1.8 GB of compiler memory under ASan+UBSan at -O1 with full
  # debug info (scripts/test's sanitizer build is a Debug build): line tables only there.
  set_source_files_properties(src/beam/modal_eigen.cpp PROPERTIES
                              COMPILE_OPTIONS "$<$<CONFIG:Debug>:-g1>")
  add_library(azimuth::beam ALIAS azimuth_beam)
  if(TARGET azimuth_beam_native)
    target_link_libraries(azimuth_beam_native PUBLIC azimuth_native)
    # GCC 12 false positive inside Eigen's AVX-512 GEMM packing (SparseLU) under -march=native.
    target_compile_options(azimuth_beam_native PRIVATE -Wno-maybe-uninitialized)
    add_library(azimuth::beam_native ALIAS azimuth_beam_native)
  else()
    add_library(azimuth::beam_native ALIAS azimuth_beam)
  endif()
endif()

# --- install + export --------------------------------------------------------------------------
install(TARGETS azimuth EXPORT azimuthTargets)
install(TARGETS azimuth_openmp EXPORT azimuthOpenMPTargets)
install(DIRECTORY include/azimuth DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT azimuthTargets NAMESPACE azimuth::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/azimuth)
install(EXPORT azimuthOpenMPTargets NAMESPACE azimuth::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/azimuth)
configure_package_config_file(cmake/azimuthConfig.cmake.in
  ${PROJECT_BINARY_DIR}/azimuthConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/azimuth)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/azimuthConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${PROJECT_BINARY_DIR}/azimuthConfig.cmake
              ${PROJECT_BINARY_DIR}/azimuthConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/azimuth)
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/azimuth/data)
install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/azimuth)

if(AZIMUTH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(AZIMUTH_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(AZIMUTH_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(AZIMUTH_BUILD_FUZZ)
  enable_testing()
  add_subdirectory(fuzz)
endif()
