// The particle kernels precompiled in azimuth::compiled, through the run-time dispatch: the
// active instruction set's variant against the scalar reference (every kernel, float and double,
// velocity and gradient, direct sum and treecode, both core choices, self and external targets),
// the evaluators on top of it, the choice of the instruction set, its override and its errors.
//
// ctest runs this file once per instruction set built (AZIMUTH_VPM_ISA=baseline|avx2|avx512,
// through tests/isa_gate.cpp: a skip on a CPU without it), once with the automatic choice, once
// with an invalid AZIMUTH_VPM_ISA (the hidden case [bad-env]) and, where qemu-x86_64 is installed,
// the cases [cpu] on emulated CPUs without AVX-512 and without AVX2.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "azimuth/wake/vortex_particles/dispatch.hpp"
#include "azimuth/wake/vortex_particles/evaluators.hpp"
#include "azimuth/wake/vortex_particles/induction_reference.hpp"
#include "azimuth/wake/vortex_particles/induction_simd.hpp"
#include "azimuth/wake/vortex_particles/treecode.hpp"
#include "vpm_test_fields.hpp"

using namespace azimuth::vpm;
using namespace vpm_test;
using Catch::Matchers::Contains;

namespace {

static_assert(kernels_dispatched, "test_vpm_dispatch links azimuth::compiled");
static_assert(detail::dispatched<winckelmans_leonard, float, float, default_simd_tuning>);
static_assert(detail::dispatched<gaussian, double, double, default_simd_tuning>);
// float storage with double output, another tuning: compiled in this unit
static_assert(!detail::dispatched<winckelmans_leonard, float, double, default_simd_tuning>);
static_assert(
    !detail::dispatched<winckelmans_leonard, float, float, simd_tuning{.centred = false}>);

/// A kernel of the caller's own (Winckelmans-Leonard under another name): not precompiled.
struct my_kernel : winckelmans_leonard {
  static constexpr std::string_view name = "my_kernel";
};
static_assert(regularization<my_kernel>);
static_assert(!detail::dispatched<my_kernel, float, float, default_simd_tuning>);

constexpr instruction_set all_sets[] = {instruction_set::baseline, instruction_set::avx2,
                                        instruction_set::avx512};

/// The xsimd architecture the variant of s must report (the -m flags of CMakeLists.txt).
std::string expected_architecture(instruction_set s) {
  switch (s) {
    case instruction_set::avx2:
      return "fma3+avx2";
    case instruction_set::avx512:
      return "avx512bw";
    default:
      return simd_arch::name();  // this unit's: both are compiled for the baseline target
  }
}

bool is_built(instruction_set s) {
  const auto b = built_instruction_sets();
  return std::find(b.begin(), b.end(), s) != b.end();
}

/// Normwise error of components [c0, c1): max |a - b| / max |b|.
template <class A>
double max_error(const output<A>& a, const output<double>& b, std::size_t c0, std::size_t c1) {
  double e = 0, r = 0;
  for (std::size_t i = c0 * b.m; i < c1 * b.m; ++i) {
    e = std::max(e, std::abs(double(a.data[i]) - b.data[i]));
    r = std::max(r, std::abs(b.data[i]));
  }
  return e / r;
}

/// The scalar double reference of src on tgt (the same float-rounded values as the kernels').
template <class Kernel>
output<double> reference(const buffers<double>& src, const buffers<double>& tgt, bool grad,
                         const induction_options& opt) {
  output<double> r(tgt.x.size(), grad);
  induce_reference<Kernel, double>(src.src(), tgt.tgt(), r.view(), opt);
  return r;
}

/// The kernels of kernels.hpp: all of them are precompiled, in every build (the sanitizers' too).
#define AZIMUTH_DISPATCH_TEST_KERNELS singular, rosenhead_moore, winckelmans_leonard, gaussian

}  // namespace

TEST_CASE("the dispatcher runs a built instruction set this CPU supports", "[dispatch][cpu]") {
  const std::vector<instruction_set> built = built_instruction_sets();
  REQUIRE(!built.empty());
  CHECK(built.front() == instruction_set::baseline);
  CHECK(cpu_supports(instruction_set::baseline));
  const instruction_set active = active_instruction_set();
  INFO("active: " << instruction_set_name(active) << " (" << active_architecture() << ")");
  CHECK(is_built(active));
  CHECK(cpu_supports(active));
  CHECK(std::string(active_architecture()) == expected_architecture(active));
  // what the ctest that runs this knows of the CPU (the emulated ones: tests/CMakeLists.txt)
  if (const char* e = std::getenv("AZIMUTH_TEST_EXPECTED_ISA"))
    CHECK(active == parse_instruction_set(e));
  const char* env = std::getenv("AZIMUTH_VPM_ISA");
  if (env && *env) {
    CHECK(active == parse_instruction_set(env));  // the override
  } else {
    // the automatic choice: the widest built instruction set this CPU runs
    instruction_set widest = instruction_set::baseline;
    for (instruction_set s : all_sets)
      if (is_built(s) && cpu_supports(s)) widest = s;
    CHECK(active == widest);
  }
}

TEMPLATE_TEST_CASE("the dispatched kernels match the scalar reference", "[dispatch]",
                   AZIMUTH_DISPATCH_TEST_KERNELS) {
  INFO("variant " << instruction_set_name(active_instruction_set()) << " (" << active_architecture()
                  << "), kernel " << TestType::name);
  // cores of 0.4 h: the treecode's far field is in use (as in test_tree_kernels); external
  // targets, not scaled down under the sanitizers (see there)
  const field f = random_field(sized(2400), 0.4, 8).rounded<float>();
  const field ext = random_field(700, 0.4, 9).rounded<float>();
  const buffers<float> sf(f), ef(ext);
  const buffers<double> sd(f), ed(ext);
  for (bool self : {true, false})
    for (bool sym : {false, true})
      for (bool grad : {false, true}) {
        INFO("self " << self << " symmetric core " << sym << " gradient " << grad);
        induction_options opt;
        opt.self = self;
        opt.symmetric_core = sym;
        opt.threads = 2;
        const buffers<float>& tf = self ? sf : ef;
        const buffers<double>& td = self ? sd : ed;
        const std::size_t m = td.x.size();
        const output<double> ref = reference<TestType>(sd, td, grad, opt);
        const std::size_t nc = grad ? 12 : 3;
        // direct sums: the bounds of test_vpm_kernels
        output<float> df(m, grad);
        induce_simd<TestType, float>(sf.src(), tf.tgt(), df.view(), opt);
        CHECK(all_finite(df));
        CHECK(max_error(df, ref, 0, 3) < 1e-5);
        if (grad) CHECK(max_error(df, ref, 3, nc) < 1e-5);
        output<double> dd(m, grad);
        induce_simd<TestType, double>(sd.src(), td.tgt(), dd.view(), opt);
        CHECK(max_error(dd, ref, 0, 3) < 1e-12);
        if (grad) CHECK(max_error(dd, ref, 3, nc) < 1e-12);
        // treecodes: the bounds of test_tree_kernels
        output<float> tr(m, grad);
        tree_workspace<float> ws;
        induce_tree<TestType, float>(sf.src(), tf.tgt(), tr.view(), opt, tree_params{}, ws);
        CHECK(all_finite(tr));
        // the far field is in use (Rosenhead-Moore's regularization matters beyond this field:
        // test_tree_kernels), and its statistics come back through the caller's workspace
        if (!std::is_same_v<TestType, rosenhead_moore>) CHECK(ws.stats.m2l > 0);
        CHECK(ws.stats.near_pairs > 0);
        CHECK(rel_rms(tr, ref, 0, 3) < 1e-4);
        if (grad) CHECK(rel_rms(tr, ref, 3, nc) < 3e-4);
        output<double> trd(m, grad);
        tree_workspace<double> wsd;
        induce_tree<TestType, double>(sd.src(), td.tgt(), trd.view(), opt, tree_params{}, wsd);
        CHECK(rel_rms(trd, ref, 0, 3) < 1e-4);
        if (grad) CHECK(rel_rms(trd, ref, 3, nc) < 3e-4);
      }
}

TEST_CASE("the dispatched velocity on a dense field (centred blocks) matches the reference",
          "[dispatch]") {
  // cores of 2 h: the sorted, centred formulation of the velocity on compact blocks
  const field f = random_field(sized(3000), 2.0, 21).rounded<float>();
  const buffers<float> sf(f);
  const buffers<double> sd(f);
  for (bool sym : {false, true}) {
    induction_options opt;
    opt.self = true;
    opt.symmetric_core = sym;
    const output<double> ref = reference<winckelmans_leonard>(sd, sd, false, opt);
    output<float> df(f.size(), false);
    induce_simd<winckelmans_leonard, float>(sf.src(), sf.tgt(), df.view(), opt);
    CHECK(max_error(df, ref, 0, 3) < 1e-5);
    output<double> dd(f.size(), false);
    induce_simd<winckelmans_leonard, double>(sd.src(), sd.tgt(), dd.view(), opt);
    CHECK(max_error(dd, ref, 0, 3) < 1e-12);
  }
}

TEST_CASE("the dispatched kernels do not depend on the thread count", "[dispatch]") {
  const field f = random_field(sized(3000), 0.5, 5).rounded<float>();
  const buffers<float> sf(f);
  for (bool grad : {false, true}) {
    output<float> d1(f.size(), grad), d2(f.size(), grad), t1(f.size(), grad), t2(f.size(), grad);
    induction_options opt;
    opt.self = true;
    opt.threads = 1;
    induce_simd<winckelmans_leonard, float>(sf.src(), sf.tgt(), d1.view(), opt);
    induce_tree<winckelmans_leonard, float>(sf.src(), sf.tgt(), t1.view(), opt);
    opt.threads = 2;
    induce_simd<winckelmans_leonard, float>(sf.src(), sf.tgt(), d2.view(), opt);
    induce_tree<winckelmans_leonard, float>(sf.src(), sf.tgt(), t2.view(), opt);
    CHECK(d1.data == d2.data);
    CHECK(t1.data == t2.data);
  }
}

TEST_CASE("the evaluators run the dispatched kernels", "[dispatch]") {
  const field f = random_field(sized(3000), 0.4, 12).rounded<float>();
  const buffers<float> sf(f);
  const buffers<double> sd(f);
  induction_options opt;
  opt.self = true;
  const output<double> ref = reference<winckelmans_leonard>(sd, sd, true, opt);
  tree_evaluator tree;
  tree.crossover = 0;  // always the tree
  output<float> t(f.size(), true);
  tree.induce<winckelmans_leonard, float>(sf.src(), sf.tgt(), t.view(), opt);
  CHECK(tree.last_was_tree());
  CHECK(tree.stats<float>().m2l > 0);
  CHECK(rel_rms(t, ref, 0, 3) < 1e-4);
  CHECK(rel_rms(t, ref, 3, 12) < 3e-4);
  // a second call reuses the variant's buffers, kept in the evaluator, with the same result
  output<float> t2(f.size(), true);
  tree.induce<winckelmans_leonard, float>(sf.src(), sf.tgt(), t2.view(), opt);
  CHECK(t2.data == t.data);
  output<double> d(f.size(), true);
  simd_evaluator::induce<winckelmans_leonard, double>(sd.src(), sd.tgt(), d.view(), opt);
  CHECK(max_error(d, ref, 0, 3) < 1e-12);
  CHECK(max_error(d, ref, 3, 12) < 1e-12);
}

TEST_CASE("kernels, outputs and tunings that are not precompiled compile in the caller",
          "[dispatch]") {
  const field f = random_field(sized(1500), 1.0, 3).rounded<float>();
  const buffers<float> sf(f);
  const buffers<double> sd(f);
  induction_options opt;
  opt.self = true;
  const output<double> ref = reference<winckelmans_leonard>(sd, sd, false, opt);
  output<float> a(f.size(), false), b(f.size(), false);
  output<double> c(f.size(), false);
  induce_simd<my_kernel, float>(sf.src(), sf.tgt(), a.view(), opt);
  induce_simd<winckelmans_leonard, float, float, simd_tuning{.centred = false}>(sf.src(), sf.tgt(),
                                                                                b.view(), opt);
  induce_simd<winckelmans_leonard, float, double>(sf.src(), sf.tgt(), c.view(), opt);
  CHECK(max_error(a, ref, 0, 3) < 1e-5);
  CHECK(max_error(b, ref, 0, 3) < 1e-5);
  CHECK(max_error(c, ref, 0, 3) < 1e-5);
}

TEST_CASE("each instruction set can be selected in one process", "[dispatch][cpu]") {
  const instruction_set initial = active_instruction_set();
  const field f = random_field(sized(900), 1.0, 4).rounded<float>();
  const buffers<float> sf(f);
  const buffers<double> sd(f);
  induction_options opt;
  opt.self = true;
  const output<double> ref = reference<gaussian>(sd, sd, true, opt);
  instruction_set current = initial;
  for (instruction_set s : all_sets) {
    INFO("instruction set " << instruction_set_name(s));
    if (!is_built(s)) {
      REQUIRE_THROWS_WITH(select_instruction_set(s), Contains("was not built"));
      CHECK(active_instruction_set() == current);  // unchanged
    } else if (!cpu_supports(s)) {
      REQUIRE_THROWS_AS(select_instruction_set(s), azimuth::parameter_error);
      REQUIRE_THROWS_WITH(select_instruction_set(s), Contains("this CPU lacks"));
      CHECK(active_instruction_set() == current);
    } else {
      select_instruction_set(s);
      current = s;
      CHECK(active_instruction_set() == s);
      CHECK(std::string(active_architecture()) == expected_architecture(s));
      output<float> d(f.size(), true), t(f.size(), true);
      induce_simd<gaussian, float>(sf.src(), sf.tgt(), d.view(), opt);
      CHECK(max_error(d, ref, 0, 12) < 1e-5);
      // one workspace across instruction sets: each variant replaces the other's buffers
      static tree_workspace<float> ws;
      induce_tree<gaussian, float>(sf.src(), sf.tgt(), t.view(), opt, tree_params{}, ws);
      CHECK(rel_rms(t, ref, 0, 3) < 1e-4);
    }
  }
  select_best_instruction_set();
  instruction_set widest = instruction_set::baseline;
  for (instruction_set s : all_sets)
    if (is_built(s) && cpu_supports(s)) widest = s;
  CHECK(active_instruction_set() == widest);
  select_instruction_set(initial);
  CHECK(active_instruction_set() == initial);
}

TEST_CASE("an error inside a precompiled variant reaches the caller as its type", "[dispatch]") {
  // induce_tree validates its parameters before the call; the variant validates them again, so
  // its own entry called with an invalid order throws from inside the variant's object (whose
  // type information is a local copy: the catch must still match the type)
  const field f = random_field(200, 1.0, 7);
  const buffers<float> sf(f);
  output<float> o(f.size(), false);
  tree_params p;
  p.order = 1;
  tree_workspace<float> ws;
  const auto& entries = azimuth::detail::vpm_dispatch::active_variant().entries<float>(
      azimuth::detail::vpm_dispatch::shipped_kernel_index<winckelmans_leonard>);
  auto call = [&] {
    entries.tree(sf.src(), sf.tgt(), o.view(), induction_options{}, p, ws.dispatched, ws.stats);
  };
  REQUIRE_THROWS_AS(call(), azimuth::parameter_error);
  REQUIRE_THROWS_WITH(call(), Contains("tree_params.order"));
}

TEST_CASE("instruction set names", "[dispatch]") {
  for (instruction_set s : all_sets) CHECK(parse_instruction_set(instruction_set_name(s)) == s);
  REQUIRE_THROWS_AS(parse_instruction_set("avx512f"), azimuth::parameter_error);
  REQUIRE_THROWS_WITH(parse_instruction_set("sse9", "AZIMUTH_VPM_ISA"),
                      Contains("AZIMUTH_VPM_ISA") && Contains("unknown instruction set 'sse9'"));
}

// Hidden: ctest runs it alone with AZIMUTH_VPM_ISA=nonsense (test_vpm_dispatch_bad_env).
TEST_CASE("an invalid AZIMUTH_VPM_ISA is an error at the first kernel call", "[.bad-env]") {
  const field f = random_field(100, 1.0, 6);
  const buffers<float> sf(f);
  output<float> o(f.size(), false);
  REQUIRE_THROWS_WITH(active_instruction_set(),
                      Contains("AZIMUTH_VPM_ISA") && Contains("unknown instruction set"));
  auto call = [&] { induce_simd<winckelmans_leonard, float>(sf.src(), sf.tgt(), o.view(), {}); };
  REQUIRE_THROWS_AS(call(), azimuth::parameter_error);
  // nothing was chosen: selecting explicitly still works
  select_instruction_set(instruction_set::baseline);
  CHECK(active_instruction_set() == instruction_set::baseline);
}
