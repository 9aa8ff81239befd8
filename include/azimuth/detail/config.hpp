// Every configuration macro of the library in one place: sanitizer detection, where the compiled
// parts live (header-only or azimuth::compiled), forced inlining of the particle kernels.
#pragma once

// --- sanitizers --------------------------------------------------------------------------------
// AZIMUTH_ASAN is 1 under -fsanitize=address, else 0. GCC says so with __SANITIZE_ADDRESS__,
// clang with __has_feature(address_sanitizer). The library uses it for one thing only: not to
// force-inline the particle kernels' pair loops in an instrumented build (AZIMUTH_VPM_INLINE
// below); the tests use it to size their problems.
#if defined(__SANITIZE_ADDRESS__)
#define AZIMUTH_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define AZIMUTH_ASAN 1
#endif
#endif
#ifndef AZIMUTH_ASAN
#define AZIMUTH_ASAN 0
#endif

// AZIMUTH_UBSAN: 1 under -fsanitize=undefined where the compiler says so (clang's
// __has_feature(undefined_behavior_sanitizer); __SANITIZE_UNDEFINED__ where defined), else 0.
// The fuzz driver uses either to reach the sanitizers' runtime interface.
#if defined(__SANITIZE_UNDEFINED__)
#define AZIMUTH_UBSAN 1
#elif defined(__has_feature)
#if __has_feature(undefined_behavior_sanitizer)
#define AZIMUTH_UBSAN 1
#endif
#endif
#ifndef AZIMUTH_UBSAN
#define AZIMUTH_UBSAN 0
#endif

// --- separate compilation (azimuth::compiled) ---------------------------------------------------
// AZIMUTH_BEAM_SEPARATE_COMPILATION (defined by the CMake target azimuth::compiled for its
// users): the headers declare the Hodges beam's non-template functions and the definitions
// (blade/hodges_beam/detail/*.hxx) are compiled once, in src/beam/*.cpp, instead of in every
// translation unit that includes the beam. It changes where the code is compiled, never what it
// computes. The element kernels and the sparse LU are large: compiled under ASan+UBSan at -O1
// each translation unit took minutes and gigabytes (docs/theory_beam.md §7).
#if defined(AZIMUTH_BEAM_SEPARATE_COMPILATION)
#define AZIMUTH_BEAM_DECL
#else
#define AZIMUTH_BEAM_DECL inline
#endif

// AZIMUTH_CASE_SEPARATE_COMPILATION (defined by azimuth::compiled for its users): the case
// layer's runner, run_rotor_case (case/run.hpp), with its six solver stacks, is declared only and
// compiled once, in src/case/run.cpp; without it every translation unit that runs cases compiles
// the six stacks.
#if defined(AZIMUTH_CASE_SEPARATE_COMPILATION) && !defined(AZIMUTH_CASE_IMPLEMENTATION)
#define AZIMUTH_CASE_DECLARATION_ONLY 1
#else
#define AZIMUTH_CASE_DECLARATION_ONLY 0
#endif

// AZIMUTH_CASE_READER_SEPARATE_COMPILATION (defined by azimuth::compiled for its users when it
// was built with toml++): the rotor case reader, io::read_rotor_case (io/rotor_case_reader.hpp),
// is declared only and compiled once, in src/case/reader.cpp; its users do not compile toml++.
#if defined(AZIMUTH_CASE_READER_SEPARATE_COMPILATION) && \
    !defined(AZIMUTH_CASE_READER_IMPLEMENTATION)
#define AZIMUTH_CASE_READER_DECLARATION_ONLY 1
#else
#define AZIMUTH_CASE_READER_DECLARATION_ONLY 0
#endif
#if defined(AZIMUTH_CASE_READER_SEPARATE_COMPILATION)
#define AZIMUTH_CASE_READER_DECL
#else
#define AZIMUTH_CASE_READER_DECL inline
#endif

// AZIMUTH_VPM_DISPATCH (defined by azimuth::compiled for its users when the particle kernels are
// precompiled per instruction set): the shipped kernels' sums go to the variant chosen at run
// time (wake/vortex_particles/dispatch.hpp).

// --- forced inlining of the particle kernels -----------------------------------------------------
// Forces inlining of the pair loops (GCC gives up on them inside the large driver functions, and
// a call boundary sends the accumulators through memory). Not under AddressSanitizer: the
// instrumented, force-inlined copies take minutes to compile and the checks do not need them.
#if defined(__GNUC__) && !AZIMUTH_ASAN
#define AZIMUTH_VPM_INLINE [[gnu::always_inline]] inline
#define AZIMUTH_VPM_LAMBDA_INLINE __attribute__((always_inline))
#else
#define AZIMUTH_VPM_INLINE inline
#define AZIMUTH_VPM_LAMBDA_INLINE
#endif
