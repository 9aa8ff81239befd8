# Google Benchmark micro-benchmarks (Release). -march=native comes with AZIMUTH_NATIVE=ON (as
# scripts/bench builds them, the binaries the figures in docs/ come from), not by default.
find_package(benchmark REQUIRED)
file(GLOB azimuth_bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM azimuth_bench_sources ${CMAKE_CURRENT_SOURCE_DIR}/beam.cpp
                 ${CMAKE_CURRENT_SOURCE_DIR}/pch_host.cpp)
function(azimuth_bench_setup target)
  # azimuth::compiled: the precompiled particle kernels, chosen at run time (in a build without
  # AZIMUTH_NATIVE the benchmarks' own code is SSE2; rows *_local/ time the header's code compiled
  # here)
  target_link_libraries(${target} PRIVATE azimuth::openmp azimuth_examples_common
                        azimuth::compiled azimuth_warnings azimuth_native benchmark::benchmark)
  target_compile_definitions(${target} PRIVATE AZIMUTH_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
endfunction()
# The benchmarks' precompiled header: Google Benchmark and the library's third-party headers
# (top-level CMakeLists.txt, azimuth_precompile_third_party), parsed once.
add_library(azimuth_bench_pch OBJECT ${CMAKE_CURRENT_SOURCE_DIR}/pch_host.cpp)
azimuth_bench_setup(azimuth_bench_pch)
azimuth_precompile_third_party(azimuth_bench_pch ${AZIMUTH_NATIVE} <benchmark/benchmark.h>)
foreach(src IN LISTS azimuth_bench_sources)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  azimuth_bench_setup(${name})
  target_precompile_headers(${name} REUSE_FROM azimuth_bench_pch)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  # the compile options the benchmark gets, usage requirements included, for the check below
  file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/${name}_compile_options.txt
       CONTENT "$<TARGET_PROPERTY:${name},COMPILE_OPTIONS>\n")
  if(AZIMUTH_BUILD_TESTS)
    add_test(NAME bench_${name}_honours_native
             COMMAND ${CMAKE_COMMAND} -DFILE=${CMAKE_CURRENT_BINARY_DIR}/${name}_compile_options.txt
                     -DNATIVE=${AZIMUTH_NATIVE} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_native.cmake)
  endif()
endforeach()

# The beam benchmark: target beam_bench (the driver examples/beam owns the target name "beam"),
# built as build/bench/beam.
add_executable(beam_bench ${CMAKE_CURRENT_SOURCE_DIR}/beam.cpp)
target_link_libraries(beam_bench PRIVATE azimuth::azimuth azimuth_warnings azimuth_native
                                         benchmark::benchmark)
# -Wno-maybe-uninitialized: GCC 12 reports a false positive inside Eigen's AVX-512 GEMM packing
# (gemm_pack_rhs, reached through SparseLU's dense kernels) when built with -march=native.
target_compile_options(beam_bench PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
set_target_properties(beam_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                                            OUTPUT_NAME beam)
