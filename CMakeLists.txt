cmake_minimum_required(VERSION 3.25)
project(azimuth VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Header-only C++20 template library for rotor aeromechanics")

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# AZIMUTH_HEADER_ONLY: configure for a header-only install, which needs no build
# (`cmake -S . -B build -DAZIMUTH_HEADER_ONLY=ON && cmake --install build --prefix P`, as the
# README says): no compiled library, no tests, drivers or benchmarks.
option(AZIMUTH_HEADER_ONLY "Header-only configuration: install without building (no \
azimuth::compiled, tests, examples or benchmarks)" OFF)
set(azimuth_build_default ${PROJECT_IS_TOP_LEVEL})
if(AZIMUTH_HEADER_ONLY)
  set(azimuth_build_default OFF)
endif()
option(AZIMUTH_BUILD_TESTS "Build the Catch2 tests" ${azimuth_build_default})
option(AZIMUTH_BUILD_EXAMPLES "Build the example drivers" ${azimuth_build_default})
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

# --- azimuth::compiled: the compiled part of the library (optional; installed and exported) -----
# The headers alone are the library (azimuth::azimuth). azimuth::compiled adds, compiled once:
#  - the Hodges beam's non-template functions (src/beam/): its users see declarations only
#    (AZIMUTH_BEAM_SEPARATE_COMPILATION, include/azimuth/detail/config.hpp);
#  - the case layer's runner, run_rotor_case with its six solver stacks (src/case/run.cpp,
#    AZIMUTH_CASE_SEPARATE_COMPILATION), and with toml++ the rotor case reader
#    (src/case/reader.cpp, AZIMUTH_CASE_READER_SEPARATE_COMPILATION);
#  - with AZIMUTH_DISPATCH, the particle kernels (src/vpm/: the kernels of kernels.hpp, float and
#    double, velocity and gradient, direct sum and treecode) for the baseline and for each
#    instruction set of AZIMUTH_DISPATCH_ISAS, chosen at run time by CPUID; its users' calls of
#    induce_simd / induce_tree go there (AZIMUTH_VPM_DISPATCH, wake/vortex_particles/dispatch.hpp).
# The library target carries no -march; docs/building.md has the targets, options and costs.
option(AZIMUTH_COMPILED "Build (and install) the compiled library azimuth::compiled: the Hodges \
beam's non-template functions and the particle kernels with run-time instruction-set dispatch. \
OFF: header-only, our tests and drivers then compile everything in their own units"
       ${azimuth_build_default})
set(azimuth_dispatch_default OFF)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$" AND CMAKE_SYSTEM_NAME STREQUAL "Linux")
  set(azimuth_dispatch_default ON)
endif()
option(AZIMUTH_DISPATCH "With AZIMUTH_COMPILED: precompile the particle kernels for several \
instruction sets and choose one at run time (x86-64 Linux, GNU ld and objcopy)"
       ${azimuth_dispatch_default})
set(AZIMUTH_DISPATCH_ISAS "avx2;avx512" CACHE STRING
    "Instruction sets the particle kernels are precompiled for beside the baseline (subset of avx2;avx512)")
set(azimuth_compiled_built OFF)
set(azimuth_dispatch_built OFF)
if(AZIMUTH_COMPILED)
  set(azimuth_compiled_built ON)
  # four units: parsing the beam's headers is most of a unit's cost (src/beam/model.cpp)
  set(azimuth_beam_sources src/beam/model.cpp src/beam/solve.cpp src/beam/modal.cpp
                           src/beam/modal_eigen.cpp)
  if(TARGET tomlplusplus::tomlplusplus)
    # and the rotor case reader (io::read_rotor_case), compiled once
    list(APPEND azimuth_beam_sources src/beam/beam_case.cpp src/case/reader.cpp)
  endif()
  # the case layer's runner (run_rotor_case: the six solver stacks), compiled once
  list(APPEND azimuth_beam_sources src/case/run.cpp)
  # Eigen's dense EigenSolver alone is 1.8 GB of compiler memory under ASan+UBSan at -O1 with full
  # debug info (scripts/test's sanitizer build is a Debug build): line tables only there.
  set_source_files_properties(src/beam/modal_eigen.cpp PROPERTIES
                              COMPILE_OPTIONS "$<$<CONFIG:Debug>:-g1>")

  # The kernel variants: one object library per instruction set (its -m flags), whose objects are
  # linked into one relocatable object with every symbol local but its entry
  # azimuth_vpm_variant_<isa> (ld -r, objcopy): inline code outside the instruction set's
  # namespace (the standard library, the octree) is then not shared between the variants, where
  # the linker could otherwise give the baseline variant an AVX-512 copy of it.
  set(azimuth_dispatch_objects)
  set(azimuth_dispatch_isas)
  if(AZIMUTH_DISPATCH)
    include(CheckCXXCompilerFlag)
    # GNU ld (ld.bfd: lld, which CMake may pick with clang, has no --force-group-allocation)
    find_program(AZIMUTH_LD NAMES ld.bfd ld)
    find_program(AZIMUTH_OBJCOPY NAMES objcopy ${CMAKE_OBJCOPY})
    set(azimuth_ld_help "")
    if(AZIMUTH_LD)
      execute_process(COMMAND ${AZIMUTH_LD} --help OUTPUT_VARIABLE azimuth_ld_help ERROR_QUIET)
    endif()
    if(NOT azimuth_ld_help MATCHES "--force-group-allocation" OR NOT AZIMUTH_OBJCOPY)
      message(FATAL_ERROR "AZIMUTH_DISPATCH needs GNU ld (with --force-group-allocation) and "
                          "objcopy (binutils), or -DAZIMUTH_DISPATCH=OFF")
    endif()
    set(azimuth_isa_flags_baseline "")
    set(azimuth_isa_flags_avx2 -mavx2 -mfma)
    set(azimuth_isa_flags_avx512 -mavx2 -mfma -mavx512f -mavx512cd -mavx512dq -mavx512bw -mavx512vl)
    set(azimuth_dispatch_isas baseline)
    foreach(isa IN LISTS AZIMUTH_DISPATCH_ISAS)
      if(NOT isa MATCHES "^(avx2|avx512)$")
        message(FATAL_ERROR "AZIMUTH_DISPATCH_ISAS: unknown instruction set '${isa}' (known: avx2, avx512)")
      endif()
      string(REPLACE ";" " " flags "${azimuth_isa_flags_${isa}}")
      check_cxx_compiler_flag("${flags}" azimuth_compiler_has_${isa})
      if(azimuth_compiler_has_${isa})
        list(APPEND azimuth_dispatch_isas ${isa})
      else()
        message(STATUS "azimuth: the compiler lacks ${flags}: no ${isa} kernels")
      endif()
    endforeach()
    set(azimuth_vpm_sources src/vpm/variant.cpp src/vpm/simd_float.cpp src/vpm/simd_double.cpp
                            src/vpm/tree_float.cpp src/vpm/tree_double.cpp)
    foreach(isa IN LISTS azimuth_dispatch_isas)
      set(lib azimuth_vpm_${isa})
      add_library(${lib} OBJECT ${azimuth_vpm_sources})
      target_link_libraries(${lib} PRIVATE azimuth::azimuth azimuth_warnings)
      if(OpenMP_CXX_FOUND)
        target_link_libraries(${lib} PRIVATE OpenMP::OpenMP_CXX)
      endif()
      # GCC: weak rather than STB_GNU_UNIQUE definitions of inline static data, which objcopy
      # would leave global
      target_compile_options(${lib} PRIVATE ${azimuth_isa_flags_${isa}}
                             $<$<CXX_COMPILER_ID:GNU>:-fno-gnu-unique>)
      target_compile_definitions(${lib} PRIVATE AZIMUTH_VPM_VARIANT=${isa})
      if(BUILD_SHARED_LIBS)
        set_target_properties(${lib} PROPERTIES POSITION_INDEPENDENT_CODE ON)
      endif()
      set(obj ${PROJECT_BINARY_DIR}/azimuth_vpm_${isa}.o)
      add_custom_command(OUTPUT ${obj}
        COMMAND ${AZIMUTH_LD} -r -d --force-group-allocation -o ${obj} $<TARGET_OBJECTS:${lib}>
        COMMAND ${AZIMUTH_OBJCOPY} --keep-global-symbol=azimuth_vpm_variant_${isa} ${obj}
        DEPENDS ${lib} $<TARGET_OBJECTS:${lib}>
        COMMAND_EXPAND_LISTS VERBATIM
        COMMENT "azimuth: the ${isa} particle kernels as one object with one global symbol")
      list(APPEND azimuth_dispatch_objects ${obj})
    endforeach()
    set(azimuth_dispatch_built ON)
    string(REPLACE ";" ", " azimuth_dispatch_list "${azimuth_dispatch_isas}")
    message(STATUS "azimuth: particle kernels precompiled for ${azimuth_dispatch_list}")
  endif()

  # azimuth::compiled (installed) and, for the drivers under AZIMUTH_NATIVE, azimuth_beam_native:
  # the beam compiled -march=native, since Eigen's fixed-size types must be laid out alike in the
  # library and its users (the kernel variants are the same objects in both).
  foreach(isa IN LISTS azimuth_dispatch_isas)
    string(TOUPPER ${isa} ISA)
    set_property(SOURCE src/vpm/dispatch.cpp APPEND PROPERTY COMPILE_DEFINITIONS
                 AZIMUTH_VPM_HAVE_${ISA}=1)
  endforeach()
  set(azimuth_compiled_variants azimuth_compiled)
  if(AZIMUTH_NATIVE AND AZIMUTH_NATIVE_EXAMPLES AND AZIMUTH_BUILD_EXAMPLES)
    list(APPEND azimuth_compiled_variants azimuth_beam_native)
  endif()
  foreach(lib IN LISTS azimuth_compiled_variants)
    add_library(${lib} ${azimuth_beam_sources})
    target_link_libraries(${lib} PUBLIC azimuth::azimuth PRIVATE $<BUILD_INTERFACE:azimuth_warnings>)
    if(TARGET tomlplusplus::tomlplusplus)
      target_link_libraries(${lib} PUBLIC tomlplusplus::tomlplusplus)
      target_compile_definitions(${lib} PUBLIC AZIMUTH_CASE_READER_SEPARATE_COMPILATION)
    endif()
    target_compile_definitions(${lib} PUBLIC AZIMUTH_BEAM_SEPARATE_COMPILATION
                                              AZIMUTH_CASE_SEPARATE_COMPILATION)
    if(azimuth_dispatch_built)
      target_sources(${lib} PRIVATE src/vpm/dispatch.cpp ${azimuth_dispatch_objects})
      # the users' calls of the shipped kernels go to the precompiled variants, and so do the
      # case runner's (compiled here)
      target_compile_definitions(${lib} INTERFACE AZIMUTH_VPM_DISPATCH)
      set_property(SOURCE src/case/run.cpp APPEND PROPERTY COMPILE_DEFINITIONS AZIMUTH_VPM_DISPATCH)
      if(OpenMP_CXX_FOUND)
        # the variants' OpenMP runtime (their threads follow the caller: dispatch.hpp)
        target_link_libraries(${lib} PRIVATE $<LINK_ONLY:OpenMP::OpenMP_CXX>)
      endif()
    endif()
  endforeach()
  if(OpenMP_CXX_FOUND)
    # the case runner's own parallel parts and the threads it gives the kernels follow _OPENMP
    separate_arguments(azimuth_openmp_flags UNIX_COMMAND "${OpenMP_CXX_FLAGS}")
    set_property(SOURCE src/case/run.cpp APPEND PROPERTY COMPILE_OPTIONS ${azimuth_openmp_flags})
    foreach(lib IN LISTS azimuth_compiled_variants)
      target_link_libraries(${lib} PRIVATE $<LINK_ONLY:OpenMP::OpenMP_CXX>)
    endforeach()
  endif()
  set_target_properties(azimuth_compiled PROPERTIES EXPORT_NAME compiled)
  # x86-64: Eigen's alignment of the library's own build (16 bytes, SSE2) for its users too, so
  # that a user compiled with -mavx or -march=native lays out the beam's fixed-size Eigen members
  # and allocates Eigen's memory as the library does (Eigen's EIGEN_MAX_ALIGN_BYTES, meant for this).
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
    target_compile_definitions(azimuth_compiled PUBLIC EIGEN_MAX_ALIGN_BYTES=16)
  endif()
  add_library(azimuth::compiled ALIAS azimuth_compiled)
  if(TARGET azimuth_beam_native)
    target_link_libraries(azimuth_beam_native PUBLIC azimuth_native)
    # GCC 12 false positive inside Eigen's AVX-512 GEMM packing (SparseLU) under -march=native.
    target_compile_options(azimuth_beam_native PRIVATE -Wno-maybe-uninitialized)
  endif()
else()
  # header-only: our tests and drivers compile the beam and the kernels themselves
  add_library(azimuth_compiled INTERFACE)
  target_link_libraries(azimuth_compiled INTERFACE azimuth::azimuth)
  add_library(azimuth::compiled ALIAS azimuth_compiled)
endif()
# What our tests (azimuth::beam) and drivers (azimuth::beam_native) link.
add_library(azimuth::beam ALIAS azimuth_compiled)
if(TARGET azimuth_beam_native)
  add_library(azimuth::beam_native ALIAS azimuth_beam_native)
else()
  add_library(azimuth::beam_native ALIAS azimuth_compiled)
endif()

# --- install + export --------------------------------------------------------------------------
install(TARGETS azimuth EXPORT azimuthTargets)
install(TARGETS azimuth_openmp EXPORT azimuthOpenMPTargets)
install(DIRECTORY include/azimuth DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT azimuthTargets NAMESPACE azimuth::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/azimuth)
install(EXPORT azimuthOpenMPTargets NAMESPACE azimuth::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/azimuth)
if(azimuth_compiled_built)
  install(TARGETS azimuth_compiled EXPORT azimuthCompiledTargets)
  install(EXPORT azimuthCompiledTargets NAMESPACE azimuth::
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/azimuth)
endif()
# what the installed package's config needs to know of this build (cmake/azimuthConfig.cmake.in)
set(AZIMUTH_CONFIG_COMPILED ${azimuth_compiled_built})
set(AZIMUTH_CONFIG_COMPILED_OPENMP OFF)
if(azimuth_dispatch_built AND OpenMP_CXX_FOUND)
  set(AZIMUTH_CONFIG_COMPILED_OPENMP ON)
endif()
set(AZIMUTH_CONFIG_COMPILED_TOML OFF)
if(azimuth_compiled_built AND TARGET tomlplusplus::tomlplusplus)
  set(AZIMUTH_CONFIG_COMPILED_TOML ON)
endif()
set(AZIMUTH_CONFIG_DISPATCH_ISAS "${azimuth_dispatch_isas}")
configure_package_config_file(cmake/azimuthConfig.cmake.in
  ${PROJECT_BINARY_DIR}/azimuthConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/azimuth)
# header-only: any architecture; with the compiled library, the one it was built for
set(azimuth_arch_independent ARCH_INDEPENDENT)
if(azimuth_compiled_built)
  set(azimuth_arch_independent)
endif()
write_basic_package_version_file(${PROJECT_BINARY_DIR}/azimuthConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ${azimuth_arch_independent})
install(FILES ${PROJECT_BINARY_DIR}/azimuthConfig.cmake
              ${PROJECT_BINARY_DIR}/azimuthConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/azimuth)
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/azimuth/data)
install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/azimuth)

if(AZIMUTH_HEADER_ONLY AND (AZIMUTH_COMPILED OR AZIMUTH_BUILD_TESTS OR AZIMUTH_BUILD_EXAMPLES OR
                            AZIMUTH_BUILD_BENCH))
  message(FATAL_ERROR "AZIMUTH_HEADER_ONLY builds nothing: leave AZIMUTH_COMPILED, "
                      "AZIMUTH_BUILD_TESTS, AZIMUTH_BUILD_EXAMPLES and AZIMUTH_BUILD_BENCH off")
endif()
# azimuth_precompile_third_party(<target> <native> [header...]): the precompiled header of our
# tests, drivers and benchmarks: the given headers (Catch2, CLI11, Google Benchmark), then the
# third-party headers the library uses (Boost.Odeint's steppers, the standard library and, for a
# target built without -march=native, Eigen with its sparse LU and eigensolvers and xsimd),
# parsed once per build instead of once per unit. No azimuth header: a unit sees of the library
# what it includes (a precompiled rotor solver had made `detail` ambiguous in a test that uses
# namespace azimuth::blade). Under -march=native GCC 12 does not keep in a precompiled header the
# pragmas of azimuth/detail/intrinsics.hpp that silence its false -Wuninitialized of AVX-512 (bug
# 105593; it broke the native benchmarks): the headers that parse the x86 intrinsics stay out.
function(azimuth_precompile_third_party target native)
  set(headers ${ARGN} <boost/numeric/odeint/integrate/integrate_adaptive.hpp>
      <boost/numeric/odeint/stepper/euler.hpp> <boost/numeric/odeint/stepper/generation.hpp>
      <boost/numeric/odeint/stepper/runge_kutta4.hpp>
      <boost/numeric/odeint/stepper/runge_kutta_dopri5.hpp> <algorithm> <array> <chrono>
      <cmath> <cstdio> <filesystem> <functional> <map> <optional> <random> <span> <sstream>
      <string> <tuple> <variant> <vector>)
  if(NOT native)
    list(APPEND headers <Eigen/Dense> <Eigen/Eigenvalues> <Eigen/SparseLU> <xsimd/xsimd.hpp>)
  endif()
  target_precompile_headers(${target} PRIVATE ${headers})
endfunction()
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
