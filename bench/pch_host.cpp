// Builds the benchmarks' precompiled header (bench/CMakeLists.txt, azimuth_bench_pch); no code.
