# Fuzz targets of the readers (docs/fuzzing.md). Each target is one source file defining
# LLVMFuzzerTestOneInput with azimuth_fuzz::run_input (fuzz_target.hpp), added with
# azimuth_add_fuzz_target. AZIMUTH_FUZZ_ENGINE:
#   driver     (default) links fuzz/driver.cpp, a seeded mutation loop (any compiler; scripts/test
#              builds it in the ASan + UBSan build and runs a fixed number of inputs per target);
#   libfuzzer  clang's coverage-guided libFuzzer with ASan + UBSan (scripts/fuzz).
set(AZIMUTH_FUZZ_ENGINE "driver" CACHE STRING "driver (seeded mutation loop) or libfuzzer (clang)")
set_property(CACHE AZIMUTH_FUZZ_ENGINE PROPERTY STRINGS driver libfuzzer)
set(AZIMUTH_FUZZ_RUNS 3000 CACHE STRING "mutated inputs per fuzz target in ctest")
if(NOT AZIMUTH_FUZZ_ENGINE STREQUAL "libfuzzer")
  # the mutation driver, compiled once for every target
  add_library(azimuth_fuzz_driver OBJECT ${CMAKE_CURRENT_SOURCE_DIR}/driver.cpp)
  target_link_libraries(azimuth_fuzz_driver PRIVATE azimuth::azimuth azimuth_warnings)
  target_include_directories(azimuth_fuzz_driver PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endif()

# azimuth_add_fuzz_target(<name> <source> SEEDS <file or directory>... [GLOB <pattern>...])
#   builds fuzz_<name> and adds the ctest fuzz_<name>: the seeds (files, or every file of the
#   directories matching the GLOB patterns, e.g. *.cld) and AZIMUTH_FUZZ_RUNS mutants from seed 1.
function(azimuth_add_fuzz_target name source)
  cmake_parse_arguments(F "" "" "SEEDS;GLOB" ${ARGN})
  set(target fuzz_${name})
  add_executable(${target} ${source})
  # The mutation driver's targets link the readers compiled once in azimuth::compiled (the rotor
  # and beam case readers are compiled there, instrumented like the rest of this build); libFuzzer
  # needs the reader's code in its own, coverage-instrumented unit: header-only.
  if(AZIMUTH_FUZZ_ENGINE STREQUAL "libfuzzer")
    target_link_libraries(${target} PRIVATE azimuth::azimuth azimuth_warnings)
  else()
    target_link_libraries(${target} PRIVATE azimuth::compiled azimuth_warnings)
  endif()
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR})
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  # the seed corpus: one directory per target in the build tree
  set(corpus ${CMAKE_CURRENT_BINARY_DIR}/seeds_${name})
  file(REMOVE_RECURSE ${corpus})
  file(MAKE_DIRECTORY ${corpus})
  foreach(s IN LISTS F_SEEDS)
    if(IS_DIRECTORY ${s})
      if(F_GLOB)
        foreach(g IN LISTS F_GLOB)
          file(GLOB files ${s}/${g})
          file(COPY ${files} DESTINATION ${corpus})
        endforeach()
      else()
        file(GLOB files ${s}/*)
        file(COPY ${files} DESTINATION ${corpus})
      endif()
    else()
      file(COPY ${s} DESTINATION ${corpus})
    endif()
  endforeach()
  if(AZIMUTH_FUZZ_ENGINE STREQUAL "libfuzzer")
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined
                                             -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
    # libFuzzer writes new inputs into its first corpus directory: a scratch copy for ctest
    set(scratch ${CMAKE_CURRENT_BINARY_DIR}/corpus_${name})
    file(MAKE_DIRECTORY ${scratch})
    add_test(NAME ${target}
             COMMAND ${target} -runs=${AZIMUTH_FUZZ_RUNS} -seed=1 -timeout=10 -max_len=16384
                     -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/${target}- ${scratch} ${corpus})
  else()
    target_link_libraries(${target} PRIVATE azimuth_fuzz_driver)
    add_test(NAME ${target}
             COMMAND ${target} --runs ${AZIMUTH_FUZZ_RUNS} --seed 1 --timeout-ms 2000
                     --save ${CMAKE_CURRENT_BINARY_DIR}/${target}-crash-input ${corpus})
  endif()
  # abort on a sanitizer report, so that the driver's SIGABRT handler saves the input (GCC links
  # UBSan's runtime apart from ASan's: its own options)
  set_tests_properties(${target} PROPERTIES LABELS fuzz TIMEOUT 300 ENVIRONMENT
    "ASAN_OPTIONS=detect_leaks=1:abort_on_error=1;UBSAN_OPTIONS=print_stacktrace=1:abort_on_error=1")
endfunction()

# seeds: the test inputs (valid and malformed), the real tables, and the inputs of past findings
set(airfoil_seeds ${PROJECT_SOURCE_DIR}/tests/data/airfoil ${PROJECT_SOURCE_DIR}/data
                  ${CMAKE_CURRENT_SOURCE_DIR}/regressions)
azimuth_add_fuzz_target(cld ${CMAKE_CURRENT_SOURCE_DIR}/cld.cpp SEEDS ${airfoil_seeds} GLOB *.cld)
azimuth_add_fuzz_target(c81_fixed ${CMAKE_CURRENT_SOURCE_DIR}/c81_fixed.cpp SEEDS ${airfoil_seeds}
                        GLOB *.c81)
azimuth_add_fuzz_target(c81_free ${CMAKE_CURRENT_SOURCE_DIR}/c81_free.cpp SEEDS ${airfoil_seeds}
                        GLOB *.c81)
azimuth_add_fuzz_target(c81_auto ${CMAKE_CURRENT_SOURCE_DIR}/c81_auto.cpp SEEDS ${airfoil_seeds}
                        GLOB *.c81 *.cld)
if(tomlplusplus_FOUND)
  azimuth_add_fuzz_target(rotor_case ${CMAKE_CURRENT_SOURCE_DIR}/rotor_case.cpp
                          SEEDS ${PROJECT_SOURCE_DIR}/examples/rotor/cases
                                ${PROJECT_SOURCE_DIR}/tests/data/cases
                                ${CMAKE_CURRENT_SOURCE_DIR}/regressions GLOB *.toml)
  target_link_libraries(fuzz_rotor_case PRIVATE tomlplusplus::tomlplusplus)
  target_compile_definitions(fuzz_rotor_case PRIVATE
                             AZIMUTH_FUZZ_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
endif()
if(tomlplusplus_FOUND)
  azimuth_add_fuzz_target(beam_case ${CMAKE_CURRENT_SOURCE_DIR}/beam_case.cpp
                          SEEDS ${PROJECT_SOURCE_DIR}/examples/beam/cases
                                ${PROJECT_SOURCE_DIR}/tests/data/beam
                                ${CMAKE_CURRENT_SOURCE_DIR}/regressions GLOB *.toml)
  target_link_libraries(fuzz_beam_case PRIVATE tomlplusplus::tomlplusplus)
endif()
