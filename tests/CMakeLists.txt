# One executable per test file (test_*.cpp): small translation units keep compile time down and
# let ctest run them in parallel. The Catch2 main is compiled once.
find_package(Catch2 2.13 REQUIRED)
# A build with -fsanitize in CMAKE_CXX_FLAGS (scripts/test's clang ASan + UBSan build)
set(azimuth_sanitized_build OFF)
set(azimuth_test_args)
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=")
  set(azimuth_sanitized_build ON)
  # Catch2 test spec: every case not tagged [long] (nor hidden: an exclusion alone selects them)
  set(azimuth_test_args "~[long]~[.]")
endif()

add_library(azimuth_catch_main OBJECT catch_main.cpp)
target_link_libraries(azimuth_catch_main PUBLIC Catch2::Catch2)
# Catch2's runner (its main, reporters, registries) is compiled once per build, at -O1 and, in a
# sanitizer build, without instrumentation: it is not what the tests test, and its -O3 or
# instrumented copy was 17 s (g++) and 31 s (clang ASan+UBSan) of compile time.
target_compile_options(azimuth_catch_main PRIVATE -O1
                       $<$<BOOL:${azimuth_sanitized_build}>:-fno-sanitize=all>)

file(GLOB azimuth_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
# *_tu.cpp: extra translation units of a test (not tests of their own)
list(FILTER azimuth_test_sources EXCLUDE REGEX "_tu\\.cpp$")
# Tests of the header-only path of the particle kernels: they compile the kernels themselves
# and do not link azimuth::compiled (whose precompiled variants test_vpm_dispatch tests).
set(azimuth_header_only_tests test_vpm_kernels test_vpm_isa)
# What every test gets: the libraries (azimuth::compiled: the beam compiled once and, with
# AZIMUTH_DISPATCH, the precompiled particle kernels), warnings, -O1 in Release, the data
# directories.
function(azimuth_test_setup target)
  if(NOT target IN_LIST azimuth_header_only_tests)
    target_link_libraries(${target} PRIVATE azimuth::beam)
  endif()
  target_link_libraries(${target} PRIVATE azimuth::openmp azimuth_examples_common
                                          azimuth_warnings azimuth_catch_main Catch2::Catch2)
  # -O1 in Release: 40 % less compile time than -O3 and 20 % less than -O2 (scripts/test builds
  # every test twice; docs/building.md); the drivers and benchmarks keep -O3.
  # At -O1, GCC 12's -Wmaybe-uninitialized reports a std::optional of an Eigen vector copied in
  # a test as maybe uninitialized (the false positive of GCC bug 80635); the library's own
  # translation units (src/beam) and the drivers keep the warning at -O3, clang's sanitizer build
  # its -Wuninitialized.
  target_compile_options(${target} PRIVATE $<$<CONFIG:Release>:-O1>
                         $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
  target_compile_definitions(${target} PRIVATE
    AZIMUTH_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
    AZIMUTH_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    AZIMUTH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    AZIMUTH_CASES_DIR="${PROJECT_SOURCE_DIR}/examples/rotor/cases")
endfunction()

# One precompiled header for the tests of the same flags (not the instruction-set variants, nor,
# in a header-only build, the tests that read beam cases: toml++'s usage requirements add
# definitions): Catch2 and the library's third-party headers (top-level CMakeLists.txt,
# azimuth_precompile_third_party; the tests take no -march).
set(AZIMUTH_TEST_PCH ON CACHE BOOL "Precompiled header for the tests")
if(AZIMUTH_TEST_PCH)
  add_library(azimuth_test_pch OBJECT pch_host.cpp)
  azimuth_test_setup(azimuth_test_pch)
  azimuth_precompile_third_party(azimuth_test_pch OFF <catch2/catch.hpp>)
endif()
# Tests left out of the sanitizer build: physics validations whose code runs under the
# sanitizers in other tests. The rigid hinged blade with frozen inflow (17 Harris points, the
# per-blade step regression, the closed form, the harmonic balance): test_rotor_solver,
# test_rigid_hinged, test_inflow, test_rotor_cases. The full trim: test_rotor_cases (the UH-60A
# case trims thrust and hub moments). The hingeless rotor: test_elastic_blade (the elastic blade
# in the rotor) and the beam tests with a clamped root. Together about 150 s of compile time and
# 55 s of run time there.
# The case layer's composing snippet (test_composing_case: the six stacks of the runner again):
# test_rotor_cases and test_restart run the runner under the sanitizers. The solver snippets of
# docs/composing.md (test_composing: the rigid and elastic blades in frozen and free wakes, 31 s of
# compile and 21 s of run time there): test_rotor_solver, test_elastic_blade, test_free_wake_wing
# and test_restart run those stacks under the sanitizers.
set(azimuth_sanitizer_skip test_harris_validation test_harris_regression test_composing_case
                           test_composing
                           test_flapping_closed_form test_flapping_harmonic_balance test_full_trim
                           test_hingeless_rotor)
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag("-mavx2 -mfma" azimuth_has_avx2)
check_cxx_compiler_flag("-mavx512f -mavx512cd -mavx512dq -mavx512bw -mavx512vl" azimuth_has_avx512)
foreach(src IN LISTS azimuth_test_sources)
  get_filename_component(name ${src} NAME_WE)
  # Tests that read TOML case files (the rotor's, the beam's) are built only with toml++
  # (libtomlplusplus-dev). Every test sees the Hodges beam compiled once (azimuth::beam, top-level
  # CMakeLists.txt: a static library, so a test that does not use it links nothing of it).
  file(READ ${src} azimuth_test_text)
  string(FIND "${azimuth_test_text}" "azimuth/io/beam_case.hpp" azimuth_beam_case)
  set(azimuth_needs_toml OFF)
  if(name MATCHES "^test_rotor_case" OR NOT azimuth_beam_case EQUAL -1)
    set(azimuth_needs_toml ON)
  endif()
  if(name STREQUAL "test_vpm_dispatch" AND NOT azimuth_dispatch_built)
    continue()  # the precompiled kernels are not built (AZIMUTH_COMPILED or AZIMUTH_DISPATCH off)
  endif()
  if(azimuth_needs_toml AND NOT tomlplusplus_FOUND)
    message(STATUS "azimuth: toml++ not found, ${name} is not built")
    continue()
  endif()
  if(azimuth_sanitized_build AND name IN_LIST azimuth_sanitizer_skip)
    continue()
  endif()
  add_executable(${name} ${src})
  azimuth_test_setup(${name})
  if(azimuth_needs_toml)
    target_link_libraries(${name} PRIVATE tomlplusplus::tomlplusplus)
  endif()
  # the rotor and beam case readers are compiled in azimuth::compiled (which carries toml++'s
  # definitions to every test): their tests take the precompiled header too
  if(AZIMUTH_TEST_PCH AND NOT name IN_LIST azimuth_header_only_tests
     AND (azimuth_compiled_built OR azimuth_beam_case EQUAL -1))
    target_precompile_headers(${name} REUSE_FROM azimuth_test_pch)
  endif()
  # [long] test cases (Catch2 tag) take tens of seconds under the sanitizers and repeat code paths
  # that a shorter case of the same file runs there: the sanitizer build leaves them out.
  if(name STREQUAL "test_vpm_isa")
    # the AVX2 unit's kernels run in their own case, through isa_gate (below)
    add_test(NAME ${name} COMMAND ${name} "~[avx2]")  # (it has no [long] cases)
  else()
    add_test(NAME ${name} COMMAND ${name} ${azimuth_test_args})
  endif()
endforeach()

# The longest tests start first (ctest orders by COST where it has no timings of its own, as on a
# fresh clone): the run's tail is then not one long test started last. Seconds, roughly, as
# measured in scripts/test's Release run.
foreach(t test_harris_regression:50 test_elastic_blade:25 test_rotor_solver:20
          test_beam_transient:12 test_vpm_kernels:12 test_rotor_cases:10)
  string(REPLACE ":" ";" t "${t}")
  list(GET t 0 name)
  list(GET t 1 cost)
  if(TEST ${name})
    set_tests_properties(${name} PROPERTIES COST ${cost})
  endif()
endforeach()

# isa_gate <isa> <program> [args]: runs the program on a CPU with the instruction set, else exits
# 77, which the tests below declare as their skip code (ctest prints "Skipped").
add_executable(isa_gate ${CMAKE_CURRENT_SOURCE_DIR}/isa_gate.cpp)
target_link_libraries(isa_gate PRIVATE azimuth_warnings)
# azimuth_gated_test(<name> <isa> <test target> [args...]): ctest <name> runs the target through
# isa_gate, with AZIMUTH_VPM_ISA=<isa> in its environment.
function(azimuth_gated_test name isa target)
  add_test(NAME ${name} COMMAND isa_gate ${isa} $<TARGET_FILE:${target}> ${ARGN})
  set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE 77 ENVIRONMENT AZIMUTH_VPM_ISA=${isa})
endfunction()

# The precompiled kernels of azimuth::compiled: test_vpm_dispatch with the automatic choice (above),
# then forced to each instruction set built (AZIMUTH_VPM_ISA; skipped on a CPU without it), and
# with an invalid AZIMUTH_VPM_ISA.
if(TARGET test_vpm_dispatch)
  foreach(isa IN LISTS azimuth_dispatch_isas)
    azimuth_gated_test(test_vpm_dispatch_${isa} ${isa} test_vpm_dispatch ${azimuth_test_args})
  endforeach()
  add_test(NAME test_vpm_dispatch_bad_env COMMAND test_vpm_dispatch "[bad-env]")
  set_tests_properties(test_vpm_dispatch_bad_env PROPERTIES ENVIRONMENT AZIMUTH_VPM_ISA=nonsense)
  # On emulated CPUs without AVX-512 (Haswell) and without AVX2 (Nehalem), where qemu-x86_64
  # (Debian qemu-user, optional) is installed: the automatic choice, the errors of the sets the
  # CPU lacks, and the kernels of the others in the same binary, with no AVX-512 instruction
  # reached (not under the sanitizers, whose shadow memory qemu-user does not map).
  find_program(AZIMUTH_QEMU qemu-x86_64)
  if(AZIMUTH_QEMU AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$"
     AND NOT azimuth_sanitized_build)
    foreach(cpu Haswell:avx2 Nehalem:baseline)
      string(REPLACE ":" ";" cpu_isa ${cpu})
      list(GET cpu_isa 0 model)
      list(GET cpu_isa 1 expected)
      if(NOT expected IN_LIST azimuth_dispatch_isas)
        set(expected baseline)
      endif()
      add_test(NAME test_vpm_dispatch_qemu_${model}
               COMMAND ${AZIMUTH_QEMU} -cpu ${model} $<TARGET_FILE:test_vpm_dispatch> "[cpu]")
      set_tests_properties(test_vpm_dispatch_qemu_${model} PROPERTIES
                           ENVIRONMENT AZIMUTH_TEST_EXPECTED_ISA=${expected})
    endforeach()
  endif()
  # each variant's object exports its entry alone and has no static constructors
  find_program(AZIMUTH_NM NAMES nm ${CMAKE_NM})
  find_program(AZIMUTH_READELF NAMES readelf ${CMAKE_READELF})
  if(AZIMUTH_NM AND AZIMUTH_READELF)
    add_test(NAME test_vpm_variant_objects
             COMMAND ${CMAKE_COMMAND} -DNM=${AZIMUTH_NM} -DREADELF=${AZIMUTH_READELF}
                     "-DOBJECTS=${azimuth_dispatch_objects}" "-DISAS=${azimuth_dispatch_isas}"
                     -DSANITIZED=${azimuth_sanitized_build}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/check_variant_objects.cmake)
  endif()
endif()

# test_vpm_isa links a baseline and an AVX2 translation unit of the same kernel headers
if(azimuth_has_avx2)
  target_sources(test_vpm_isa PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/test_vpm_isa_avx2_tu.cpp)
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/test_vpm_isa_avx2_tu.cpp
                              PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
  target_compile_definitions(test_vpm_isa PRIVATE AZIMUTH_TEST_HAS_AVX2_TU)
  azimuth_gated_test(test_vpm_isa_avx2 avx2 test_vpm_isa "[avx2]")
endif()

# The SIMD kernel test again for wider instruction sets (batch width follows the compile target):
# AVX2 + FMA and AVX-512, where the compiler has the flags; each runs through isa_gate, so that a
# CPU without the instruction set reports it as skipped.
set(azimuth_isa_avx2 -mavx2 -mfma)
set(azimuth_isa_avx512 -mavx2 -mfma -mavx512f -mavx512cd -mavx512dq -mavx512bw -mavx512vl)
set(AZIMUTH_TEST_ISA_VARIANTS "avx2;avx512" CACHE STRING
    "Extra instruction sets the SIMD kernel test is also built for (subset of avx2;avx512)")
foreach(isa IN LISTS AZIMUTH_TEST_ISA_VARIANTS)
  if(azimuth_has_${isa})
    set(name test_vpm_kernels_${isa})
    add_executable(${name} ${CMAKE_CURRENT_SOURCE_DIR}/test_vpm_kernels.cpp)
    target_link_libraries(${name} PRIVATE azimuth::openmp azimuth_warnings azimuth_catch_main
                                          Catch2::Catch2)
    target_compile_options(${name} PRIVATE ${azimuth_isa_${isa}} $<$<CONFIG:Release>:-O1>)
    target_compile_definitions(${name} PRIVATE AZIMUTH_TEST_ISA_VARIANT)
    azimuth_gated_test(${name} ${isa} ${name})
  endif()
endforeach()

add_subdirectory(packaging)

# scripts/gather_rotor_runs.py on a made-up folder of two sweeps (tests/test_gather_rotor_runs.py),
# where Python 3 is installed
find_program(AZIMUTH_PYTHON3 NAMES python3 PATHS /usr/bin)
if(AZIMUTH_PYTHON3)
  add_test(NAME test_gather_rotor_runs
           COMMAND ${AZIMUTH_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_gather_rotor_runs.py
                   ${PROJECT_SOURCE_DIR}/scripts/gather_rotor_runs.py)
endif()

# docs/composing.md's code is what tests/test_composing*.cpp compile and run
if(AZIMUTH_PYTHON3)
  add_test(NAME composing_doc_in_sync
           COMMAND ${AZIMUTH_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_composing_doc.py
                   ${PROJECT_SOURCE_DIR}/docs/composing.md ${CMAKE_CURRENT_SOURCE_DIR})
endif()
