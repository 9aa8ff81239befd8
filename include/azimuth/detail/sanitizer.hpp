// Whether this translation unit is built with AddressSanitizer or UBSan, for GCC and clang alike.
#pragma once

// AZIMUTH_ASAN is 1 under -fsanitize=address, else 0. GCC says so with __SANITIZE_ADDRESS__,
// clang with __has_feature(address_sanitizer). The library uses it for one thing only: not to
// force-inline the particle kernels' pair loops in an instrumented build
// (wake/vortex_particles/detail/simd_isa.hpp); the tests use it to size their problems.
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
