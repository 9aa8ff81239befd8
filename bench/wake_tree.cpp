// Benchmarks of the treecode against the direct SIMD sum: velocity + gradient of N particles on
// themselves, errors against the direct sum, speedups measured in the same run.
//
// Field: N particles uniform in the unit cube, strengths uniform in [-1, 1]^3, cores 0.5 x the
// mean spacing (0.8 .. 1.2 of it): the random cube of the onbody anchor (docs/treecode.md).
// Kernel: Winckelmans-Leonard (the library default), self-interaction, non-symmetric cores.
//
// Every evaluation is bracketed by FMA-peak measurements on the same threads (peak.hpp), which
// are excluded from the reported time (PauseTiming), and every time is also converted to the
// machine's best speed of the run: t_norm = t x peak(moment) / best peak. speedup_vs_direct is the
// ratio of the normalized median times: direct at the same N if it ran, else extrapolated as N^2
// from the largest direct N measured in this run (direct runs up to 2^16).
//
//   tree/velocity_gradient/<float|double>/threads:<1|2>/<N>     N = 2^12 .. 2^20
//   tree_local/velocity_gradient/<float|double>/threads:<1|2>/<N>   N = 2^16 .. 2^18: the
//                                         header's treecode compiled in this binary (tree/ is the
//                                         precompiled one when linked with azimuth::compiled)
//   direct/velocity_gradient/<float|double>/threads:<1|2>/<N>   N = 2^12 .. 2^16
//   sweep/velocity_gradient/float/threads:2/65536/order:<p>/theta:<theta>   error vs theta
//   tune/velocity_gradient/float/threads:2/<N>/order:<p>/theta:<theta>/leaf:<L>  time and error
//                                         of settings near the default, N = 2^18, 2^20
//   cores/velocity_gradient/float/threads:2/131072/sigma_over_h:<c>         core-size dependence
//   crossover/velocity_gradient/<float|double>/threads:2             N where the tree wins
//   crossover_targets/velocity/float/threads:2/131072               targets where the tree wins
//   anchor/<kernel>/float/threads:2/<N>   onbody's setting: separate random source and target
//                                         sets in [-1, 1]^3, uniform cores, N = 1e5, 1e6
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include "azimuth/wake/vortex_particles/induction_simd.hpp"
#include "azimuth/wake/vortex_particles/treecode.hpp"
#include "kernel_summary.hpp"
#include "peak.hpp"

namespace {

using namespace azimuth::vpm;
using namespace azimuth_bench;
using kernel_t = winckelmans_leonard;
constexpr double default_core_over_spacing = 0.5;
constexpr std::size_t direct_max = std::size_t(1) << 16;
constexpr std::size_t samples = 1024;

template <class S>
const char* prec() {
  return sizeof(S) == 4 ? "float" : "double";
}

/// N particles in the cube [lo, lo + side]^3, strengths in [-a, a]^3 (or, wave, onbody's smooth
/// alpha_d = a cos((d + 0.7) 10 x_d)), cores c h (x 0.8 .. 1.2 unless uniform), h = side /
/// cbrt(N).
template <class S>
struct field {
  std::vector<S> x, y, z, ax, ay, az, sigma, out;
  field(std::size_t n, double c, unsigned seed, double lo = 0, double side = 1,
        bool uniform = false, double a = 1, bool wave = false)
      : x(n), y(n), z(n), ax(n), ay(n), az(n), sigma(n), out(12 * n) {
    std::mt19937_64 g(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0), s(-a, a);
    const double h = side / std::cbrt(double(n));
    for (std::size_t i = 0; i < n; ++i) {
      x[i] = S(lo + side * u(g));
      y[i] = S(lo + side * u(g));
      z[i] = S(lo + side * u(g));
      ax[i] = S(s(g));
      ay[i] = S(s(g));
      az[i] = S(s(g));
      sigma[i] = S(c * h * (uniform ? 1.0 : 0.8 + 0.4 * u(g)));
      if (wave) {
        ax[i] = S(a * std::cos(0.7 * 10.0 * double(x[i])));
        ay[i] = S(a * std::cos(1.7 * 10.0 * double(y[i])));
        az[i] = S(a * std::cos(2.7 * 10.0 * double(z[i])));
      }
    }
  }
  std::size_t size() const { return x.size(); }
  source_view<S> sources() const {
    return {x.data(), y.data(), z.data(), ax.data(), ay.data(), az.data(), sigma.data(), size()};
  }
  target_view<S> targets() const { return {x.data(), y.data(), z.data(), sigma.data(), size()}; }
  induced_view<S> outputs(bool grad) {
    const std::size_t n = size();
    induced_view<S> v{out.data(), out.data() + n, out.data() + 2 * n, {}};
    if (grad)
      for (std::size_t k = 0; k < 9; ++k) v.grad[k] = out.data() + (3 + k) * n;
    return v;
  }
};

/// Direct sum in double of the sources on `samples` sampled targets (indices k N / samples),
/// velocity and gradient, without the pair (i, i) (the same input values as the field's).
struct reference {
  std::vector<std::size_t> index;
  std::vector<double> u;  // 12 x samples
};

template <class S>
reference make_reference(const field<S>& f, const field<S>* targets) {
  const field<S>& t = targets ? *targets : f;
  const std::size_t n = f.size(), m = std::min(samples, t.size());
  std::vector<double> X(f.x.begin(), f.x.end()), Y(f.y.begin(), f.y.end()),
      Z(f.z.begin(), f.z.end()), AX(f.ax.begin(), f.ax.end()), AY(f.ay.begin(), f.ay.end()),
      AZ(f.az.begin(), f.az.end()), SG(f.sigma.begin(), f.sigma.end());
  reference r;
  r.index.resize(m);
  std::vector<double> tx(m), ty(m), tz(m);
  for (std::size_t k = 0; k < m; ++k) {
    r.index[k] = k * t.size() / m;
    tx[k] = double(t.x[r.index[k]]);
    ty[k] = double(t.y[r.index[k]]);
    tz[k] = double(t.z[r.index[k]]);
  }
  r.u.assign(12 * m, 0.0);
  induced_view<double> v{r.u.data(), r.u.data() + m, r.u.data() + 2 * m, {}};
  for (std::size_t k = 0; k < 9; ++k) v.grad[k] = r.u.data() + (3 + k) * m;
  induce_simd<kernel_t, double, double>(
      source_view<double>{X.data(), Y.data(), Z.data(), AX.data(), AY.data(), AZ.data(), SG.data(),
                          n},
      target_view<double>{tx.data(), ty.data(), tz.data(), nullptr, m}, v, {});
  if (!targets) {
    // the sampled targets are sources: remove the pair (i, i), whose velocity is 0 and whose
    // gradient is -1/(4 pi) f(0) eps alpha_i
    for (std::size_t k = 0; k < m; ++k) {
      const std::size_t i = r.index[k];
      const double f0 = -kernel_t::velocity_factor(0.0, SG[i] * SG[i]) / (4 * std::numbers::pi);
      const double e[9] = {0, AZ[i], -AY[i], -AZ[i], 0, AX[i], AY[i], -AX[i], 0};
      for (std::size_t q = 0; q < 9; ++q) r.u[(3 + q) * m + k] -= f0 * e[q];
    }
  }
  return r;
}

/// Relative RMS error of components [c0, c1) of out (n targets) on the reference's samples.
template <class S>
double rel_rms(const std::vector<S>& out, std::size_t n, const reference& r, std::size_t c0,
               std::size_t c1) {
  const std::size_t m = r.index.size();
  double e = 0, s = 0;
  for (std::size_t c = c0; c < c1; ++c)
    for (std::size_t k = 0; k < m; ++k) {
      const double d = double(out[c * n + r.index[k]]) - r.u[c * m + k];
      e += d * d;
      s += r.u[c * m + k] * r.u[c * m + k];
    }
  return std::sqrt(e / s);
}

// --- paired, normalized timing ----------------------------------------------------------------

/// One evaluation between two peak measurements (excluded from the benchmark's timer when
/// `state` is given: a call inside its timing loop); returns the evaluation time normalized to the
/// best per-core peak of the run [s].
template <class S, class F>
double timed(benchmark::State* state, F&& eval, int threads, double& last) {
  if (state) state->PauseTiming();
  const double before = paired_peak<S>(threads, std::clamp(0.25 * last, 2e-3, 2.5e-2));
  if (state) state->ResumeTiming();
  const auto t0 = clock_type::now();
  eval();
  const double dt = std::chrono::duration<double>(clock_type::now() - t0).count();
  if (state) state->PauseTiming();
  benchmark::ClobberMemory();
  const double after = paired_peak<S>(threads, std::clamp(0.25 * dt, 2e-3, 2.5e-2));
  if (state) state->ResumeTiming();
  last = dt;
  return dt * 0.5 * (before + after) / (double(threads) * per_core_peak<S>());
}

/// Median normalized direct times of this run: (precision bytes, threads, N) -> seconds.
std::map<std::tuple<int, int, std::size_t>, double>& direct_times() {
  static std::map<std::tuple<int, int, std::size_t>, double> m;
  return m;
}

template <class S>
void direct_eval(field<S>& f, int threads, bool grad) {
  induction_options opt;
  opt.self = true;
  opt.threads = threads;
  induce_simd<kernel_t, S, S>(f.sources(), f.targets(), f.outputs(grad), opt);
}

/// Normalized direct time at N for (S, threads): measured in this run at N, or extrapolated as
/// N^2 from the largest measured N below it; measured here (3 evaluations at min(N, 2^14)) if
/// this run has none (after the caller's timing loop: not paused, not part of its time).
template <class S>
double direct_time_at(std::size_t n, int threads) {
  auto& m = direct_times();
  const int p = int(sizeof(S));
  if (auto it = m.find({p, threads, n}); it != m.end()) return it->second;
  std::size_t n0 = 0;
  for (const auto& [key, t] : m)
    if (std::get<0>(key) == p && std::get<1>(key) == threads && std::get<2>(key) <= n)
      n0 = std::max(n0, std::get<2>(key));
  if (n0 == 0) {
    n0 = std::min<std::size_t>(n, 1 << 14);
    field<S> f(n0, default_core_over_spacing, 42);
    std::vector<double> ts;
    double last = 0.05;
    direct_eval(f, threads, true);
    for (int r = 0; r < 3; ++r)
      ts.push_back(timed<S>(
          nullptr, [&] { direct_eval(f, threads, true); }, threads, last));
    m[{p, threads, n0}] = median(ts);
  }
  const double r = double(n) / double(n0);
  return m[{p, threads, n0}] * r * r;
}

// --- benchmarks -------------------------------------------------------------------------------

template <class S>
void bm_direct(benchmark::State& state, int threads) {
  const std::size_t n = std::size_t(state.range(0));
  field<S> f(n, default_core_over_spacing, 42);
  direct_eval(f, threads, true);
  std::vector<double> ts;
  double last = 0.05;
  for (auto _ : state)
    ts.push_back(timed<S>(
        &state, [&] { direct_eval(f, threads, true); }, threads, last));
  const double t = median(ts);
  direct_times()[{int(sizeof(S)), threads, n}] = t;
  state.counters["time_normalized_s"] = t;
  state.counters["interactions_per_s"] = double(n) * double(n - 1) / t;
}

/// Tree evaluation of f (self, gradient) with parameters p; counters against the direct sum.
/// (local: the header's treecode compiled in this binary, detail::induce_tree_local, instead of
/// the public induce_tree, which is the precompiled one chosen at run time when this benchmark
/// links azimuth::compiled.)
template <class S>
void bm_tree_field(benchmark::State& state, field<S>& f, int threads, const tree_params& p,
                   bool speedup, bool local = false) {
  const std::size_t n = f.size();
  tree_workspace<S> ws;
  induction_options opt;
  opt.self = true;
  opt.threads = threads;
  auto eval = [&] {
    if (local)
      detail::induce_tree_local<kernel_t, S, S, default_simd_tuning>(f.sources(), f.targets(),
                                                                     f.outputs(true), opt, p, ws);
    else
      induce_tree<kernel_t, S, S>(f.sources(), f.targets(), f.outputs(true), opt, p, ws);
  };
  eval();  // the workspace is kept between calls in use: its allocation is not timed
  std::vector<double> ts;
  double last = 0.05;
  for (auto _ : state) ts.push_back(timed<S>(&state, eval, threads, last));
  const double t = median(ts);
  const reference ref = make_reference<S>(f, nullptr);
  const auto& st = ws.stats;
  state.counters["rel_rms_error"] = rel_rms(f.out, n, ref, 0, 3);
  state.counters["rel_rms_error_gradient"] = rel_rms(f.out, n, ref, 3, 12);
  if (speedup) state.counters["speedup_vs_direct"] = direct_time_at<S>(n, threads) / t;
  state.counters["theta"] = p.theta;
  state.counters["order"] = p.order;
  state.counters["leaf_size"] = double(p.leaf_size);
  state.counters["time_normalized_s"] = t;
  state.counters["m2l_per_particle"] = double(st.m2l) / double(n);
  state.counters["near_pairs_per_particle"] = st.near_pairs / double(n);
  const double total = st.build_s + st.upward_s + st.descent_s;
  state.counters["build_fraction"] = st.build_s / total;
  state.counters["upward_fraction"] = st.upward_s / total;
}

template <class S>
void bm_tree(benchmark::State& state, int threads, bool local) {
  field<S> f(std::size_t(state.range(0)), default_core_over_spacing, 42);
  bm_tree_field(state, f, threads, tree_params{}, !local, local);
}

void bm_sweep(benchmark::State& state, std::size_t n, int order, double theta,
              std::size_t leaf = tree_params{}.leaf_size) {
  field<float> f(n, default_core_over_spacing, 42);
  tree_params p;
  p.order = order;
  p.theta = theta;
  p.leaf_size = leaf;
  bm_tree_field(state, f, 2, p, true);
}

void bm_cores(benchmark::State& state, std::size_t n, double c) {
  field<float> f(n, c, 42);
  bm_tree_field(state, f, 2, tree_params{}, false);
}

/// Smallest N (log-interpolated between measured sizes 2^(k/2)) from which the tree is faster
/// than the direct sum, velocity + gradient of N particles on themselves.
template <class S>
void bm_crossover(benchmark::State& state, int threads) {
  double crossover = 0;
  for (auto _ : state) {
    double prev_ratio = 0, prev_n = 0;
    crossover = 0;
    for (int k = 18; k <= 34; ++k) {
      const std::size_t n = std::size_t(std::llround(std::pow(2.0, 0.5 * k)));
      field<S> f(n, default_core_over_spacing, 42);
      tree_workspace<S> ws;
      induction_options opt;
      opt.self = true;
      opt.threads = threads;
      auto tree = [&] {
        induce_tree<kernel_t, S, S>(f.sources(), f.targets(), f.outputs(true), opt, {}, ws);
      };
      auto direct = [&] { direct_eval(f, threads, true); };
      tree();
      direct();
      std::vector<double> tt, td;
      double lt = 0.01, ld = 0.01;
      for (int r = 0; r < 5; ++r) {
        tt.push_back(timed<S>(&state, tree, threads, lt));
        td.push_back(timed<S>(&state, direct, threads, ld));
      }
      const double ratio = median(td) / median(tt);  // > 1: the tree wins
      if (ratio >= 1) {
        crossover = prev_n > 0
                        ? std::exp(std::log(prev_n) + (std::log(double(n)) - std::log(prev_n)) *
                                                          std::log(prev_ratio) /
                                                          (std::log(prev_ratio) - std::log(ratio)))
                        : double(n);
        break;
      }
      prev_ratio = ratio;
      prev_n = double(n);
    }
  }
  state.counters["crossover_n"] = crossover;
}

/// Velocity at m external targets from N sources: the tree (both trees built each call) against
/// the direct sum; the smallest m (log-interpolated) from which the tree is faster.
void bm_crossover_targets(benchmark::State& state, std::size_t n) {
  const int threads = 2;
  field<float> src(n, default_core_over_spacing, 42);
  double crossover = 0;
  for (auto _ : state) {
    double prev_ratio = 0, prev_m = 0;
    crossover = 0;
    for (int k = 8; k <= 28; ++k) {
      const std::size_t m = std::size_t(std::llround(std::pow(2.0, 0.5 * k)));
      field<float> tgt(m, default_core_over_spacing, 7);
      tree_workspace<float> ws;
      induction_options opt;
      opt.threads = threads;
      auto tree = [&] {
        induce_tree<kernel_t, float, float>(src.sources(), tgt.targets(), tgt.outputs(false), opt,
                                            {}, ws);
      };
      auto direct = [&] {
        induce_simd<kernel_t, float, float>(src.sources(), tgt.targets(), tgt.outputs(false), opt);
      };
      tree();
      direct();
      std::vector<double> tt, td;
      double lt = 0.01, ld = 0.01;
      for (int r = 0; r < 5; ++r) {
        tt.push_back(timed<float>(&state, tree, threads, lt));
        td.push_back(timed<float>(&state, direct, threads, ld));
      }
      const double ratio = median(td) / median(tt);
      if (ratio >= 1) {
        crossover = prev_m > 0
                        ? std::exp(std::log(prev_m) + (std::log(double(m)) - std::log(prev_m)) *
                                                          std::log(prev_ratio) /
                                                          (std::log(prev_ratio) - std::log(ratio)))
                        : double(m);
        break;
      }
      prev_ratio = ratio;
      prev_m = double(m);
    }
  }
  state.counters["crossover_targets"] = crossover;
}

/// onbody's setting (docs/treecode.md): N sources and N other targets, uniform in [-1, 1]^3,
/// smooth strengths alpha_d = cos((d + 0.7) 10 x_d) / N (its wave_strengths), uniform cores
/// N^(-1/3) (half the mean spacing), float, 2 threads; velocity and gradient at the targets;
/// error on 1024 sampled targets.
template <class Kernel>
void bm_anchor(benchmark::State& state, std::size_t n) {
  field<float> src(n, 0.5, 12345, -1, 2, true, 1.0 / double(n), true);
  field<float> tgt(n, 0.5, 54321, -1, 2, true, 1.0 / double(n), true);
  tree_workspace<float> ws;
  induction_options opt;
  opt.threads = 2;
  auto eval = [&] {
    induce_tree<Kernel, float, float>(src.sources(), tgt.targets(), tgt.outputs(true), opt, {}, ws);
  };
  eval();
  std::vector<double> ts;
  double last = 0.5;
  for (auto _ : state) ts.push_back(timed<float>(&state, eval, 2, last));
  // reference: the direct sum of the same kernel in double on the sampled targets
  const std::size_t m = samples;
  std::vector<double> X(src.x.begin(), src.x.end()), Y(src.y.begin(), src.y.end()),
      Z(src.z.begin(), src.z.end()), AX(src.ax.begin(), src.ax.end()),
      AY(src.ay.begin(), src.ay.end()), AZ(src.az.begin(), src.az.end()),
      SG(src.sigma.begin(), src.sigma.end());
  reference ref;
  ref.index.resize(m);
  std::vector<double> tx(m), ty(m), tz(m);
  for (std::size_t k = 0; k < m; ++k) {
    ref.index[k] = k * n / m;
    tx[k] = tgt.x[ref.index[k]];
    ty[k] = tgt.y[ref.index[k]];
    tz[k] = tgt.z[ref.index[k]];
  }
  ref.u.assign(12 * m, 0.0);
  induced_view<double> v{ref.u.data(), ref.u.data() + m, ref.u.data() + 2 * m, {}};
  for (std::size_t k = 0; k < 9; ++k) v.grad[k] = ref.u.data() + (3 + k) * m;
  induce_simd<Kernel, double, double>(
      source_view<double>{X.data(), Y.data(), Z.data(), AX.data(), AY.data(), AZ.data(), SG.data(),
                          n},
      target_view<double>{tx.data(), ty.data(), tz.data(), nullptr, m}, v, {});
  state.counters["rel_rms_error"] = rel_rms(tgt.out, n, ref, 0, 3);
  state.counters["rel_rms_error_u"] = rel_rms(tgt.out, n, ref, 0, 1);  // onbody reports u only
  state.counters["rel_rms_error_gradient"] = rel_rms(tgt.out, n, ref, 3, 12);
  state.counters["time_normalized_s"] = median(ts);
  state.counters["m2l_per_particle"] = double(ws.stats.m2l) / double(n);
  state.counters["near_pairs_per_particle"] = ws.stats.near_pairs / double(n);
}

template <class S>
void register_precision() {
  const int nt = all_threads();
  std::vector<int> thread_counts = {1};
  if (nt > 1) thread_counts.push_back(2);
  for (int t : thread_counts) {
    const std::string name =
        std::string("direct/velocity_gradient/") + prec<S>() + "/threads:" + std::to_string(t);
    benchmark::RegisterBenchmark(name.c_str(), [t](benchmark::State& s) { bm_direct<S>(s, t); })
        ->Unit(benchmark::kMillisecond)
        ->RangeMultiplier(2)
        ->Range(1 << 12, int(direct_max));
  }
  for (int t : thread_counts) {
    const std::string name =
        std::string("tree/velocity_gradient/") + prec<S>() + "/threads:" + std::to_string(t);
    benchmark::RegisterBenchmark(name.c_str(),
                                 [t](benchmark::State& s) { bm_tree<S>(s, t, false); })
        ->Unit(benchmark::kMillisecond)
        ->RangeMultiplier(2)
        ->Range(1 << 12, 1 << 20);
    // the header's treecode compiled in this binary (a -march=native build: the native figure
    // that the precompiled variants of a default build are compared with)
    const std::string local =
        std::string("tree_local/velocity_gradient/") + prec<S>() + "/threads:" + std::to_string(t);
    benchmark::RegisterBenchmark(local.c_str(),
                                 [t](benchmark::State& s) { bm_tree<S>(s, t, true); })
        ->Unit(benchmark::kMillisecond)
        ->RangeMultiplier(2)
        ->Range(1 << 16, 1 << 18);
  }
}

std::string fixed(double v, int digits) {
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  register_precision<float>();
  register_precision<double>();
  // names are registered whole (no Arg, Iterations or time-type suffixes)
  for (int order : {4, 6, 8})
    for (double theta : {0.3, 0.4, 0.5, 0.6, 0.7, 0.8}) {
      const std::string name =
          "sweep/velocity_gradient/float/threads:2/65536/order:" + std::to_string(order) +
          "/theta:" + fixed(theta, 2);
      benchmark::RegisterBenchmark(name.c_str(), [order, theta](benchmark::State& s) {
        bm_sweep(s, 65536, order, theta);
      })->Unit(benchmark::kMillisecond);
    }
  // settings around the default (docs/treecode.md section 5: the choice of the default)
  struct setting {
    int order;
    double theta;
    std::size_t leaf;
  };
  for (const std::size_t n : {std::size_t(1) << 18, std::size_t(1) << 20})
    for (const setting& t : {setting{6, 0.5, 48}, setting{6, 0.5, 32}, setting{6, 0.5, 64},
                             setting{6, 0.55, 48}, setting{6, 0.55, 32}, setting{5, 0.45, 48},
                             setting{4, 0.4, 48}, setting{7, 0.6, 48}, setting{8, 0.65, 48}}) {
      const std::string name = "tune/velocity_gradient/float/threads:2/" + std::to_string(n) +
                               "/order:" + std::to_string(t.order) + "/theta:" + fixed(t.theta, 2) +
                               "/leaf:" + std::to_string(t.leaf);
      benchmark::RegisterBenchmark(name.c_str(), [n, t](benchmark::State& s) {
        bm_sweep(s, n, t.order, t.theta, t.leaf);
      })->Unit(benchmark::kMillisecond);
    }
  for (double c : {0.5, 1.0, 1.3, 2.0}) {
    const std::string name =
        "cores/velocity_gradient/float/threads:2/131072/sigma_over_h:" + fixed(c, 1);
    benchmark::RegisterBenchmark(name.c_str(), [c](benchmark::State& s) {
      bm_cores(s, 131072, c);
    })->Unit(benchmark::kMillisecond);
  }
  benchmark::RegisterBenchmark("crossover/velocity_gradient/float/threads:2",
                               [](benchmark::State& s) { bm_crossover<float>(s, 2); })
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("crossover/velocity_gradient/double/threads:2",
                               [](benchmark::State& s) { bm_crossover<double>(s, 2); })
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("crossover_targets/velocity/float/threads:2/131072",
                               [](benchmark::State& s) { bm_crossover_targets(s, 131072); })
      ->Unit(benchmark::kMillisecond);
  for (std::size_t n : {std::size_t(100000), std::size_t(1000000)})
    for (int k = 0; k < 2; ++k) {
      const std::string name = std::string("anchor/") +
                               (k ? "winckelmans_leonard" : "rosenhead_moore") +
                               "/float/threads:2/" + std::to_string(n);
      if (k)
        benchmark::RegisterBenchmark(name.c_str(), [n](benchmark::State& s) {
          bm_anchor<winckelmans_leonard>(s, n);
        })->Unit(benchmark::kMillisecond);
      else
        benchmark::RegisterBenchmark(name.c_str(), [n](benchmark::State& s) {
          bm_anchor<rosenhead_moore>(s, n);
        })->Unit(benchmark::kMillisecond);
    }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  const std::string peaks = peak_summary(), kernels = kernel_summary();
  std::fprintf(stderr, "%s\n%s\n", peaks.c_str(), kernels.c_str());
  benchmark::AddCustomContext("per_core_fma_peak", peaks);
  benchmark::AddCustomContext("kernels", kernels);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
