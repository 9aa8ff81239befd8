// Machine-peak helpers shared by the benchmarks: a register-resident FMA loop, the per-core peak,
// and evaluations bracketed by peak measurements on the same threads (paired ratios).
#pragma once

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <type_traits>
#include <vector>

#include "azimuth/detail/simd.hpp"

#if defined(_OPENMP)
#include <omp.h>
#endif

namespace azimuth_bench {

using clock_type = std::chrono::steady_clock;

inline int all_threads() {
#if defined(_OPENMP)
  return omp_get_max_threads();
#else
  return 1;
#endif
}

// --- FMA peak -----------------------------------------------------------------------------------

/// Keeps a batch in a register, opaque to the optimizer, without touching memory.
template <class B>
inline void in_register(B& x) {
  auto r = typename B::register_type(x);
#if defined(__GNUC__)
  __asm__ volatile("" : "+x"(r));
#endif
  x = B(r);
}

/// Register-resident FMA loop on xsimd batches: 12 independent accumulators (covers 2 FMA ports x
/// 4-6 cycles latency). Returns flops executed (2 per lane per FMA).
template <class S>
double fma_loop(long iters, S seed) {
  using batch = xsimd::batch<S>;
  constexpr int K = 12;
  batch acc[K];
  for (int k = 0; k < K; ++k) acc[k] = batch(seed * S(k + 1));
  batch a(S(0.999999)), b(S(1e-7));
  in_register(a);
  in_register(b);
  for (long it = 0; it < iters; ++it) {
#pragma GCC unroll 12
    for (int k = 0; k < K; ++k) acc[k] = xsimd::fma(acc[k], a, b);
#pragma GCC unroll 12
    for (int k = 0; k < K; ++k) in_register(acc[k]);
  }
  batch s = acc[0];
  for (int k = 1; k < K; ++k) s += acc[k];
  benchmark::DoNotOptimize(s);
  return double(iters) * K * batch::size * 2.0;
}

// --- the machine's widest FMA, whatever the benchmark is compiled for --------------------------
//
// fma_loop runs on the batches of the benchmark's compile target: SSE2 in a default build, where
// a kernel that dispatches to AVX-512 at run time (azimuth::compiled) would be measured against a
// quarter of the machine. The same loop on the widest vector FMA this CPU runs, compiled with
// target attributes in this binary, gives the machine's peak (fraction_of_machine_peak).

/// Vector widths of the FMA loops: the compile target's batch, or the machine's widest.
enum class fma_width { compile_target, machine };

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define AZIMUTH_BENCH_X86_FMA 1
// fma_loop with intrinsics on 512-bit (AVX-512F) or 256-bit (AVX2 + FMA) registers, compiled for
// that instruction set by a target attribute: 12 independent accumulators in named registers
// (an array of them stays in memory), opaque to the optimizer; returns the flops executed.
#define AZIMUTH_BENCH_FMA_LOOP(fn, isa, S, V, set1, fmadd, add, store, c)                      \
  __attribute__((target(isa))) inline double fn(long iters, S seed) {                          \
    V x0 = set1(seed), x1 = set1(seed * S(2)), x2 = set1(seed * S(3)), x3 = set1(seed * S(4)), \
      x4 = set1(seed * S(5)), x5 = set1(seed * S(6)), x6 = set1(seed * S(7)),                  \
      x7 = set1(seed * S(8)), x8 = set1(seed * S(9)), x9 = set1(seed * S(10)),                 \
      x10 = set1(seed * S(11)), x11 = set1(seed * S(12));                                      \
    V a = set1(S(0.999999)), b = set1(S(1e-7));                                                \
    __asm__ volatile("" : c(a), c(b));                                                         \
    for (long it = 0; it < iters; ++it) {                                                      \
      x0 = fmadd(x0, a, b);                                                                    \
      x1 = fmadd(x1, a, b);                                                                    \
      x2 = fmadd(x2, a, b);                                                                    \
      x3 = fmadd(x3, a, b);                                                                    \
      x4 = fmadd(x4, a, b);                                                                    \
      x5 = fmadd(x5, a, b);                                                                    \
      x6 = fmadd(x6, a, b);                                                                    \
      x7 = fmadd(x7, a, b);                                                                    \
      x8 = fmadd(x8, a, b);                                                                    \
      x9 = fmadd(x9, a, b);                                                                    \
      x10 = fmadd(x10, a, b);                                                                  \
      x11 = fmadd(x11, a, b);                                                                  \
      __asm__ volatile(""                                                                      \
                       : c(x0), c(x1), c(x2), c(x3), c(x4), c(x5), c(x6), c(x7), c(x8), c(x9), \
                         c(x10), c(x11));                                                      \
    }                                                                                          \
    x0 = add(add(add(x0, x1), add(x2, x3)), add(add(x4, x5), add(x6, x7)));                    \
    x0 = add(x0, add(add(x8, x9), add(x10, x11)));                                             \
    alignas(64) S out[sizeof(V) / sizeof(S)];                                                  \
    store(out, x0);                                                                            \
    benchmark::DoNotOptimize(out[0]);                                                          \
    return double(iters) * 12.0 * double(sizeof(V) / sizeof(S)) * 2.0;                         \
  }
AZIMUTH_BENCH_FMA_LOOP(fma_loop_avx512_ps, "avx512f", float, __m512, _mm512_set1_ps,
                       _mm512_fmadd_ps, _mm512_add_ps, _mm512_store_ps, "+v")
AZIMUTH_BENCH_FMA_LOOP(fma_loop_avx512_pd, "avx512f", double, __m512d, _mm512_set1_pd,
                       _mm512_fmadd_pd, _mm512_add_pd, _mm512_store_pd, "+v")
AZIMUTH_BENCH_FMA_LOOP(fma_loop_avx2_ps, "avx2,fma", float, __m256, _mm256_set1_ps, _mm256_fmadd_ps,
                       _mm256_add_ps, _mm256_store_ps, "+x")
AZIMUTH_BENCH_FMA_LOOP(fma_loop_avx2_pd, "avx2,fma", double, __m256d, _mm256_set1_pd,
                       _mm256_fmadd_pd, _mm256_add_pd, _mm256_store_pd, "+x")
#undef AZIMUTH_BENCH_FMA_LOOP
#endif

/// The widest vector FMA of this CPU: "avx512" (AVX-512F), "avx2" (AVX2 + FMA) or, elsewhere, the
/// compile target's batches.
inline const char* machine_fma_name() {
#if defined(AZIMUTH_BENCH_X86_FMA)
  if (__builtin_cpu_supports("avx512f")) return "avx512";
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return "avx2";
#endif
  return "compile target";
}

/// Lanes of scalar S per FMA of the loop of width w.
template <class S>
std::size_t fma_lanes(fma_width w) {
  const std::string m = machine_fma_name();
  if (w == fma_width::machine && m == "avx512") return 64 / sizeof(S);
  if (w == fma_width::machine && m == "avx2") return 32 / sizeof(S);
  return xsimd::batch<S>::size;
}

/// True when the machine's widest FMA has the compile target's width (then one loop serves both).
template <class S>
bool same_width() {
  return fma_lanes<S>(fma_width::machine) == fma_lanes<S>(fma_width::compile_target);
}

/// The FMA loop of width w: flops executed.
template <class S>
double fma_loop_of(fma_width w, long iters, S seed) {
#if defined(AZIMUTH_BENCH_X86_FMA)
  if (w == fma_width::machine && !same_width<S>()) {
    const bool wide = std::string(machine_fma_name()) == "avx512";
    if constexpr (std::is_same_v<S, float>)
      return wide ? fma_loop_avx512_ps(iters, seed) : fma_loop_avx2_ps(iters, seed);
    else
      return wide ? fma_loop_avx512_pd(iters, seed) : fma_loop_avx2_pd(iters, seed);
  }
#endif
  return fma_loop<S>(iters, seed);
}

/// Flop rate [flop/s] of the FMA loop of width w on `threads` threads (total over threads).
template <class S>
double measure_fma_rate(int threads, long iters, fma_width w = fma_width::compile_target) {
  const auto t0 = clock_type::now();
  double flops = 0;
#if defined(_OPENMP)
#pragma omp parallel num_threads(threads) reduction(+ : flops)
#endif
  { flops += fma_loop_of<S>(w, iters, S(1e-3)); }
  (void)threads;
  const double dt = std::chrono::duration<double>(clock_type::now() - t0).count();
  return flops / dt;
}

/// Per-core peak [flop/s] of the FMA loop of width w, best of several 1-thread runs, measured
/// once per precision and width.
template <class S>
double per_core_peak(fma_width w = fma_width::compile_target) {
  auto measure = [](fma_width v) {
    double best = 0;
    for (int r = 0; r < 7; ++r) best = std::max(best, measure_fma_rate<S>(1, 20'000'000, v));
    return best;
  };
  static const double target = measure(fma_width::compile_target);
  static const double machine = same_width<S>() ? target : measure(fma_width::machine);
  return w == fma_width::machine ? machine : target;
}

template <class S>
void bm_peak(benchmark::State& state, int threads) {
  double flops = 0, secs = 0;
  for (auto _ : state) {
    const auto t0 = clock_type::now();
    const double rate = measure_fma_rate<S>(threads, 5'000'000);
    const double dt = std::chrono::duration<double>(clock_type::now() - t0).count();
    flops += rate * dt;
    secs += dt;
  }
  const double rate = flops / secs;
  state.counters["gflop_per_s"] = benchmark::Counter(rate * 1e-9);
  state.counters["gflop_per_s_per_thread"] = benchmark::Counter(rate * 1e-9 / threads);
  state.counters["fraction_of_peak"] = benchmark::Counter(rate / (threads * per_core_peak<S>()));
  state.counters["fraction_of_machine_peak"] =
      benchmark::Counter(rate / (threads * per_core_peak<S>(fma_width::machine)));
}

/// FMA rate [flop/s] of width w on `threads` threads over about `seconds` (from the best
/// per-core peak).
template <class S>
double paired_peak(int threads, double seconds, fma_width w = fma_width::compile_target) {
  const double flops_per_iter = 12.0 * double(fma_lanes<S>(w)) * 2.0;
  const long iters = std::max(100000L, long(seconds * per_core_peak<S>(w) / flops_per_iter));
  return measure_fma_rate<S>(threads, iters, w);
}

inline double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

/// A timed evaluation and the FMA rate of its moment on the same threads.
struct paired_eval {
  double dt;            ///< evaluation time [s]
  double peak;          ///< FMA rate [flop/s] of the compile target's loop: mean of the rates
                        ///< measured right before and right after
  double machine_peak;  ///< the same for the machine's widest FMA loop
};

/// Runs eval() between two FMA peak measurements on `threads` threads, each for about a quarter
/// of the evaluation's time (2 .. 25 ms; dt_guess: the expected time, e.g. the previous
/// evaluation's). On this shared VM a core's speed moves by up to 2x within seconds; bracketing
/// the evaluation pairs it with the peak of its own moment more closely than one measurement after
/// it.
/// Where the machine's widest FMA is wider than the compile target's, both loops run, each for
/// that time, the machine's next to the evaluation (before: first the compile target's, after:
/// first the machine's).
template <class S, class F>
paired_eval eval_with_peak(F&& eval, int threads, double dt_guess) {
  const bool both = !same_width<S>();
  const double s0 = std::clamp(0.25 * dt_guess, 2e-3, 2.5e-2);
  const double before = paired_peak<S>(threads, s0);
  const double before_m = both ? paired_peak<S>(threads, s0, fma_width::machine) : before;
  const auto t0 = clock_type::now();
  eval();
  const double dt = std::chrono::duration<double>(clock_type::now() - t0).count();
  benchmark::ClobberMemory();
  const double s1 = std::clamp(0.25 * dt, 2e-3, 2.5e-2);
  const double after_m = both ? paired_peak<S>(threads, s1, fma_width::machine) : 0.0;
  const double after = paired_peak<S>(threads, s1);
  return {dt, 0.5 * (before + after), both ? 0.5 * (before_m + after_m) : 0.5 * (before + after)};
}

/// One line on the two peaks of this run (stderr and the JSON context).
inline std::string peak_summary() {
  char line[240];
  std::snprintf(line, sizeof line,
                "per-core FMA peak: float %.1f GFLOP/s, double %.1f GFLOP/s (compile target, "
                "%zu/%zu lanes); machine (%s): float %.1f GFLOP/s, double %.1f GFLOP/s",
                per_core_peak<float>() * 1e-9, per_core_peak<double>() * 1e-9,
                xsimd::batch<float>::size, xsimd::batch<double>::size, machine_fma_name(),
                per_core_peak<float>(fma_width::machine) * 1e-9,
                per_core_peak<double>(fma_width::machine) * 1e-9);
  return line;
}

}  // namespace azimuth_bench
