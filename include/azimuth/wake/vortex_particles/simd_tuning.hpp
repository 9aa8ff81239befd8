// Compile-time tuning of the SIMD induction kernel (a structural type: a template argument).
#pragma once

#include <cstddef>
#include <type_traits>

namespace azimuth::vpm {

/// The knobs of the SIMD direct sum (induce_simd) and of the near field of the treecode, given
/// as one constant template argument (`induce_simd<Kernel, S, A, simd_tuning{...}>`). The
/// defaults are the measured best on an AVX-512 core (docs/vortex_kernels.md); every value is
/// only a speed choice, results stay within the documented error bounds for any valid setting.
struct simd_tuning {
  /// Velocity on Morton-ordered compact target blocks in the centred formulation (else always
  /// the direct one).
  bool centred = true;
  /// Centred blocks also expand |x_i - x_j|^2 = |p_i|^2 + |p_j|^2 - 2 p_i.p_j (double / float):
  /// 4 operations per pair instead of 6, round-off eps (R / s)^2, bounded through kappa.
  bool expanded_double = true;
  bool expanded_float = true;
  /// Target batches per register block: unsorted velocity, centred (and the sorted path's
  /// direct fallback), velocity + gradient.
  int block_velocity = 4;
  int block_centred = 2;
  int block_gradient = 1;
  /// Float: sources per float partial sum of the sorted velocity path and of the tile of the
  /// centred blocks (then added into double; bounds the float round-off growth).
  std::size_t chunk_float = 128;
  /// Float: sources per float partial sum of the direct formulation (unsorted path, gradient).
  std::size_t chunk_direct = 512;
  /// Double: sources per tile of the centred blocks (11 arrays of per-source data, 44 KB).
  std::size_t tile_double = 512;
  /// Register blocks sharing one centre and one per-source precomputation (float / double).
  std::size_t superblock_float = 2;
  std::size_t superblock_double = 16;
  /// Compactness bound of the centred blocks: used where the block's half-diagonal R satisfies
  /// R <= kappa s_min (s_min: smallest source core), else the direct formulation.
  double kappa_float = 6.0;
  double kappa_double = 16.0;
  /// Below this many pair interactions (or fewer than two blocks per thread) a call runs
  /// serially: the OpenMP fork/join and spin-waits cost more than they save.
  double serial_pairs = double(1 << 20);

  /// Member-wise equality (the precompiled kernels of azimuth::compiled are the default tuning's).
  friend constexpr bool operator==(const simd_tuning&, const simd_tuning&) = default;

  /// Block of target batches of a formulation.
  constexpr int block(bool gradient, bool sorted) const noexcept {
    return gradient ? block_gradient : (sorted ? block_centred : block_velocity);
  }
  /// Expanded distance for scalar S.
  template <class S>
  constexpr bool expanded() const noexcept {
    return std::is_same_v<S, double> ? expanded_double : expanded_float;
  }
  /// kappa for scalar S.
  template <class S>
  constexpr double kappa() const noexcept {
    return std::is_same_v<S, double> ? kappa_double : kappa_float;
  }
  /// Register blocks per superblock for scalar S.
  template <class S>
  constexpr std::size_t superblock() const noexcept {
    return std::is_same_v<S, double> ? superblock_double : superblock_float;
  }
};

/// The default tuning.
inline constexpr simd_tuning default_simd_tuning{};

}  // namespace azimuth::vpm
