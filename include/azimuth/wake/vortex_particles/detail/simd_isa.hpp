// The instruction set of the SIMD particle code as part of its identity (an inline namespace).
#pragma once

#include "azimuth/detail/config.hpp"
#include "azimuth/detail/simd.hpp"

// Everything that instantiates the SIMD kernel (its drivers, the treecode, the evaluators) is
// declared inside `inline namespace AZIMUTH_VPM_ISA`, named after xsimd's default architecture
// of the translation unit. Callers write azimuth::vpm::induce_simd as before; two translation
// units compiled with different -m flags (say a baseline one and an AVX-512 one, selected at run
// time) then define distinct symbols instead of one symbol with two bodies, of which the linker
// would keep either. Not a tuning knob: the name is derived from the compile flags, and the
// static_assert below checks it against xsimd::default_arch.
//
// A unit compiled with AZIMUTH_VPM_DISPATCH (carried by the CMake target azimuth::compiled) calls
// the precompiled kernels of the library instead of instantiating them
// (wake/vortex_particles/dispatch.hpp), so its induce_simd and induce_tree have other bodies: its
// namespace is suffixed `_dispatch` (isa_sse2_dispatch, ...), and a program that mixes units with
// and without it gets distinct symbols rather than one symbol with two bodies.
#if XSIMD_WITH_AVX512BW
#define AZIMUTH_VPM_ISA_NAME isa_avx512bw
#define AZIMUTH_VPM_ISA_ARCH avx512bw
#elif XSIMD_WITH_AVX512DQ
#define AZIMUTH_VPM_ISA_NAME isa_avx512dq
#define AZIMUTH_VPM_ISA_ARCH avx512dq
#elif XSIMD_WITH_AVX512CD
#define AZIMUTH_VPM_ISA_NAME isa_avx512cd
#define AZIMUTH_VPM_ISA_ARCH avx512cd
#elif XSIMD_WITH_AVX512F
#define AZIMUTH_VPM_ISA_NAME isa_avx512f
#define AZIMUTH_VPM_ISA_ARCH avx512f
#elif XSIMD_WITH_FMA3_AVX2
#define AZIMUTH_VPM_ISA_NAME isa_fma3_avx2
#define AZIMUTH_VPM_ISA_ARCH fma3<xsimd::avx2>
#elif XSIMD_WITH_AVX2
#define AZIMUTH_VPM_ISA_NAME isa_avx2
#define AZIMUTH_VPM_ISA_ARCH avx2
#elif XSIMD_WITH_FMA3_AVX
#define AZIMUTH_VPM_ISA_NAME isa_fma3_avx
#define AZIMUTH_VPM_ISA_ARCH fma3<xsimd::avx>
#elif XSIMD_WITH_AVX
#define AZIMUTH_VPM_ISA_NAME isa_avx
#define AZIMUTH_VPM_ISA_ARCH avx
#elif XSIMD_WITH_FMA4
#define AZIMUTH_VPM_ISA_NAME isa_fma4
#define AZIMUTH_VPM_ISA_ARCH fma4
#elif XSIMD_WITH_FMA3_SSE
#define AZIMUTH_VPM_ISA_NAME isa_fma3_sse4_2
#define AZIMUTH_VPM_ISA_ARCH fma3<xsimd::sse4_2>
#elif XSIMD_WITH_SSE4_2
#define AZIMUTH_VPM_ISA_NAME isa_sse4_2
#define AZIMUTH_VPM_ISA_ARCH sse4_2
#elif XSIMD_WITH_SSE4_1
#define AZIMUTH_VPM_ISA_NAME isa_sse4_1
#define AZIMUTH_VPM_ISA_ARCH sse4_1
#elif XSIMD_WITH_SSSE3
#define AZIMUTH_VPM_ISA_NAME isa_ssse3
#define AZIMUTH_VPM_ISA_ARCH ssse3
#elif XSIMD_WITH_SSE3
#define AZIMUTH_VPM_ISA_NAME isa_sse3
#define AZIMUTH_VPM_ISA_ARCH sse3
#elif XSIMD_WITH_SSE2
#define AZIMUTH_VPM_ISA_NAME isa_sse2
#define AZIMUTH_VPM_ISA_ARCH sse2
#elif XSIMD_WITH_NEON64
#define AZIMUTH_VPM_ISA_NAME isa_neon64
#define AZIMUTH_VPM_ISA_ARCH neon64
#elif XSIMD_WITH_NEON
#define AZIMUTH_VPM_ISA_NAME isa_neon
#define AZIMUTH_VPM_ISA_ARCH neon
#else
#define AZIMUTH_VPM_ISA_NAME isa_generic
#endif

#define AZIMUTH_VPM_ISA_JOIN2(a, b) a##b
#define AZIMUTH_VPM_ISA_JOIN(a, b) AZIMUTH_VPM_ISA_JOIN2(a, b)
#if defined(AZIMUTH_VPM_DISPATCH)
#define AZIMUTH_VPM_ISA AZIMUTH_VPM_ISA_JOIN(AZIMUTH_VPM_ISA_NAME, _dispatch)
#else
#define AZIMUTH_VPM_ISA AZIMUTH_VPM_ISA_NAME
#endif

namespace azimuth::vpm {
inline namespace AZIMUTH_VPM_ISA {
#if defined(AZIMUTH_VPM_ISA_ARCH)
static_assert(std::is_same_v<xsimd::default_arch, xsimd::AZIMUTH_VPM_ISA_ARCH>,
              "AZIMUTH_VPM_ISA must name xsimd's default architecture");
#endif
/// The xsimd architecture this translation unit's SIMD particle code is compiled for.
using simd_arch = xsimd::default_arch;
/// A half-width architecture for remainders (AVX2 + FMA under AVX-512), or simd_arch itself.
#if XSIMD_WITH_AVX512F && XSIMD_WITH_FMA3_AVX2
using simd_half_arch = xsimd::fma3<xsimd::avx2>;
#else
using simd_half_arch = simd_arch;
#endif
}  // namespace AZIMUTH_VPM_ISA
}  // namespace azimuth::vpm

// AZIMUTH_VPM_INLINE, AZIMUTH_VPM_LAMBDA_INLINE: azimuth/detail/config.hpp
