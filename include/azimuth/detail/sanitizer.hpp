// Whether this translation unit is built with AddressSanitizer, for GCC and clang alike.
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
