// Micro-benchmarks of the vortex particle induction kernels against the machine's FMA peak.
//
// Reports interactions per second and the fraction of the measured FMA peak of the matching
// precision (30 flops per velocity interaction, 70 per velocity+gradient interaction) of the
// compile target's FMA loop (fraction_of_peak) and of the machine's widest FMA
// (fraction_of_machine_peak), for the scalar reference and the SIMD kernel in float and double
// (simd: the public induce_simd, precompiled and dispatched when linked with azimuth::compiled;
// simd_local: the header's code compiled in this binary), on 1 thread and on all threads, and
// the speedup of all threads over one (scaling/...). Each kernel evaluation is bracketed by peak
// measurements on the same threads (see eval_with_peak).
// Kernel: Winckelmans-Leonard (the library default), sources = targets = N, self-interaction.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "azimuth/detail/simd.hpp"
#include "azimuth/wake/vortex_particles/induction_reference.hpp"
#include "azimuth/wake/vortex_particles/induction_simd.hpp"
#include "kernel_summary.hpp"
#include "peak.hpp"

namespace {

using namespace azimuth::vpm;
using namespace azimuth_bench;
using kernel_t = winckelmans_leonard;

// --- kernels ------------------------------------------------------------------------------------

template <class S>
struct field {
  std::vector<S> x, y, z, ax, ay, az, sigma;
  std::vector<double> out_d;
  std::vector<S> out_s;
  explicit field(std::size_t n)
      : x(n), y(n), z(n), ax(n), ay(n), az(n), sigma(n), out_d(12 * n), out_s(12 * n) {
    std::mt19937_64 g(42);
    std::uniform_real_distribution<double> u(0.0, 1.0), a(-1.0, 1.0);
    const double h = 1.0 / std::cbrt(double(n));  // mean spacing in the unit cube
    for (std::size_t i = 0; i < n; ++i) {
      x[i] = S(u(g));
      y[i] = S(u(g));
      z[i] = S(u(g));
      ax[i] = S(a(g));
      ay[i] = S(a(g));
      az[i] = S(a(g));
      sigma[i] = S(1.3 * h * (0.8 + 0.4 * u(g)));
    }
  }
  source_view<S> sources() const {
    return {x.data(), y.data(), z.data(), ax.data(), ay.data(), az.data(), sigma.data(), x.size()};
  }
  target_view<S> targets() const { return {x.data(), y.data(), z.data(), sigma.data(), x.size()}; }
  template <class A>
  induced_view<A> outputs(std::vector<A>& o, bool grad) {
    const std::size_t n = x.size();
    induced_view<A> v{o.data(), o.data() + n, o.data() + 2 * n, {}};
    if (grad)
      for (std::size_t k = 0; k < 9; ++k) v.grad[k] = o.data() + (3 + k) * n;
    return v;
  }
};

/// Kernel evaluations, each bracketed by peak measurements (eval_with_peak); fraction_of_peak is
/// the median of the paired ratios. Manual time: the reported time per iteration is the kernel's
/// alone.
/// Which code evaluates: the scalar reference, the public induce_simd (precompiled and chosen at
/// run time when the benchmark links azimuth::compiled), or the header's code compiled in this
/// binary for its compile target (detail::induce_simd_local).
enum class path { reference, simd, local };

template <class S>
void bm_kernel(benchmark::State& state, bool grad, path how, int threads) {
  const std::size_t n = std::size_t(state.range(0));
  field<S> f(n);
  induction_options opt;
  opt.self = true;
  opt.threads = threads;
  const double flops = grad ? 70.0 : 30.0;
  const double pairs = double(n) * double(n - 1);
  double secs = 0, last = 0.04;
  long evals = 0;
  std::vector<double> ratios, machine_ratios;
  for (auto _ : state) {
    const paired_eval e = eval_with_peak<S>(
        [&] {
          if (how == path::simd)
            induce_simd<kernel_t, S, S>(f.sources(), f.targets(), f.outputs(f.out_s, grad), opt);
          else if (how == path::local)
            detail::induce_simd_local<kernel_t, S, S, default_simd_tuning>(
                f.sources(), f.targets(), f.outputs(f.out_s, grad), opt);
          else
            induce_reference<kernel_t, S>(f.sources(), f.targets(), f.outputs(f.out_d, grad), opt);
        },
        threads, last);
    state.SetIterationTime(e.dt);
    secs += e.dt;
    last = e.dt;
    ++evals;
    ratios.push_back(pairs * flops / e.dt / e.peak);
    machine_ratios.push_back(pairs * flops / e.dt / e.machine_peak);
  }
  const double rate = pairs * double(evals) / secs;
  state.counters["interactions_per_s"] = benchmark::Counter(rate);
  state.counters["gflop_per_s"] = benchmark::Counter(rate * flops * 1e-9);
  state.counters["fraction_of_peak"] = benchmark::Counter(median(ratios));
  // conservative: mean rate against the best per-core peak of the whole run
  state.counters["fraction_of_best_peak"] =
      benchmark::Counter(rate * flops / (threads * per_core_peak<S>()));
  // against the machine's widest FMA (peak.hpp): the same in a -march=native build
  state.counters["fraction_of_machine_peak"] = benchmark::Counter(median(machine_ratios));
  state.counters["fraction_of_best_machine_peak"] =
      benchmark::Counter(rate * flops / (threads * per_core_peak<S>(fma_width::machine)));
}

/// Thread scaling in one benchmark: each iteration evaluates the SIMD kernel on 1 thread and on
/// `threads` threads back to back, each bracketed by the FMA peak on as many threads, and records
/// speedup = t_1 / t_n and the machine's own peak_speedup = peak_n / peak_1 at that moment (on
/// this VM the second core is often shared with another guest, which no code can scale past);
/// speedup_normalized = speedup * threads / peak_speedup. Medians over the iterations.
template <class S>
void bm_scaling(benchmark::State& state, bool grad, int threads) {
  const std::size_t n = std::size_t(state.range(0));
  field<S> f(n);
  std::vector<double> speedups, peak_speedups, normalized;
  double last[2] = {0.04, 0.04};
  for (auto _ : state) {
    paired_eval e[2];
    for (int k = 0; k < 2; ++k) {
      induction_options opt;
      opt.self = true;
      opt.threads = k == 0 ? 1 : threads;
      e[k] = eval_with_peak<S>(
          [&] {
            induce_simd<kernel_t, S, S>(f.sources(), f.targets(), f.outputs(f.out_s, grad), opt);
          },
          opt.threads, last[k]);
      last[k] = e[k].dt;
    }
    state.SetIterationTime(e[0].dt + e[1].dt);
    speedups.push_back(e[0].dt / e[1].dt);
    peak_speedups.push_back(e[1].peak / e[0].peak);
    normalized.push_back(e[0].dt / e[1].dt * threads * e[0].peak / e[1].peak);
  }
  state.counters["speedup"] = benchmark::Counter(median(speedups));
  state.counters["peak_speedup"] = benchmark::Counter(median(peak_speedups));
  state.counters["speedup_normalized"] = benchmark::Counter(median(normalized));
  state.counters["threads"] = benchmark::Counter(threads);
}

template <class S>
const char* prec() {
  return sizeof(S) == 4 ? "float" : "double";
}

template <class S>
void register_precision() {
  const int nt = all_threads();
  std::vector<int> thread_counts = {1};
  if (nt > 1) thread_counts.push_back(nt);
  for (int t : thread_counts) {
    const std::string name = std::string("peak/fma/") + prec<S>() + "/threads:" + std::to_string(t);
    benchmark::RegisterBenchmark(name.c_str(), [t](benchmark::State& s) { bm_peak<S>(s, t); })
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);
  }
  for (bool grad : {false, true}) {
    const std::string what = grad ? "velocity_gradient" : "velocity";
    for (int t : thread_counts) {
      const std::string name = what + "/simd/" + prec<S>() + "/threads:" + std::to_string(t);
      auto* b = benchmark::RegisterBenchmark(
          name.c_str(), [grad, t](benchmark::State& s) { bm_kernel<S>(s, grad, path::simd, t); });
      b->UseManualTime()
          ->Unit(benchmark::kMillisecond)
          ->RangeMultiplier(2)
          ->Range(1 << 10, 1 << 16);
      // the header's code compiled in this binary (a -march=native build: the native figure
      // that the precompiled variants of a default build are compared with)
      const std::string local = what + "/simd_local/" + prec<S>() + "/threads:" + std::to_string(t);
      benchmark::RegisterBenchmark(
          local.c_str(), [grad, t](benchmark::State& s) { bm_kernel<S>(s, grad, path::local, t); })
          ->UseManualTime()
          ->Unit(benchmark::kMillisecond)
          ->Arg(1 << 14);
    }
    if (nt > 1) {
      const std::string name =
          "scaling/" + what + "/simd/" + prec<S>() + "/threads:" + std::to_string(nt);
      benchmark::RegisterBenchmark(name.c_str(),
                                   [grad, nt](benchmark::State& s) { bm_scaling<S>(s, grad, nt); })
          ->UseManualTime()
          ->Unit(benchmark::kMillisecond)
          ->Arg(1 << 14);
    }
    // scalar double-precision reference (serial), up to 16k
    const std::string name = what + "/reference/" + prec<S>() + "/threads:1";
    benchmark::RegisterBenchmark(
        name.c_str(), [grad](benchmark::State& s) { bm_kernel<S>(s, grad, path::reference, 1); })
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond)
        ->RangeMultiplier(2)
        ->Range(1 << 10, 1 << 14);
  }
}

}  // namespace

int main(int argc, char** argv) {
  register_precision<float>();
  register_precision<double>();
  // default --benchmark_min_time=1 (s per benchmark): 5+ paired samples for the medians at 16k in
  // double (the library default, 0.5 s, gives 2-3); set here rather than with MinTime(), which
  // would add "min_time:..." to the benchmark names
  std::vector<char*> args(argv, argv + argc);
  std::string min_time = "--benchmark_min_time=1";
  if (std::none_of(args.begin(), args.end(), [](const char* a) {
        return std::string(a).rfind("--benchmark_min_time", 0) == 0;
      }))
    args.insert(args.begin() + 1, min_time.data());
  int nargs = int(args.size());
  benchmark::Initialize(&nargs, args.data());
  argc = nargs;
  argv = args.data();
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  // in the JSON context (stdout stays valid JSON with --benchmark_format=json) and on stderr
  const std::string peaks = peak_summary(), kernels = kernel_summary();
  std::fprintf(stderr, "%s\n%s\n", peaks.c_str(), kernels.c_str());
  benchmark::AddCustomContext("per_core_fma_peak", peaks);
  benchmark::AddCustomContext("kernels", kernels);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
