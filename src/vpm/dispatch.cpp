// The run-time dispatcher of the precompiled particle kernels: which variants are built, what the
// CPU runs, the choice (once, or forced) and its queries (wake/vortex_particles/dispatch.hpp).
#include <atomic>
#include <cstdlib>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "azimuth/core/error.hpp"
#include "azimuth/wake/vortex_particles/detail/dispatch_table.hpp"
#include "azimuth/wake/vortex_particles/dispatch.hpp"

// Compiled for the baseline target (no -m flags): it runs before anything is known of the CPU.
// CMake defines AZIMUTH_VPM_HAVE_AVX2 / AZIMUTH_VPM_HAVE_AVX512 for the variants it built.
#ifndef AZIMUTH_VPM_HAVE_AVX2
#define AZIMUTH_VPM_HAVE_AVX2 0
#endif
#ifndef AZIMUTH_VPM_HAVE_AVX512
#define AZIMUTH_VPM_HAVE_AVX512 0
#endif

namespace vd = azimuth::detail::vpm_dispatch;

// The variants' entries (src/vpm/variant.cpp), each the one global symbol of its object.
extern "C" const vd::kernel_variant* azimuth_vpm_variant_baseline();
#if AZIMUTH_VPM_HAVE_AVX2
extern "C" const vd::kernel_variant* azimuth_vpm_variant_avx2();
#endif
#if AZIMUTH_VPM_HAVE_AVX512
extern "C" const vd::kernel_variant* azimuth_vpm_variant_avx512();
#endif

namespace azimuth::vpm {

namespace {

/// The variant of s, or null if it was not built. Calling an entry runs nothing of its
/// instruction set (the table is plain data), but only supported variants are ever asked.
const vd::kernel_variant* built_variant(instruction_set s) {
  switch (s) {
    case instruction_set::baseline:
      return azimuth_vpm_variant_baseline();
#if AZIMUTH_VPM_HAVE_AVX2
    case instruction_set::avx2:
      return azimuth_vpm_variant_avx2();
#endif
#if AZIMUTH_VPM_HAVE_AVX512
    case instruction_set::avx512:
      return azimuth_vpm_variant_avx512();
#endif
    default:
      return nullptr;
  }
}

bool is_built(instruction_set s) {
  switch (s) {
    case instruction_set::baseline:
      return true;
    case instruction_set::avx2:
      return AZIMUTH_VPM_HAVE_AVX2 != 0;
    case instruction_set::avx512:
      return AZIMUTH_VPM_HAVE_AVX512 != 0;
  }
  return false;
}

std::string built_list() {
  std::string s;
  for (instruction_set i : built_instruction_sets())
    s += (s.empty() ? "" : ", ") + std::string(instruction_set_name(i));
  return s;
}

/// The variant of s, checked: built and supported by this CPU (else parameter_error naming what).
const vd::kernel_variant* checked_variant(instruction_set s, std::string_view what) {
  const std::string name(instruction_set_name(s));
  if (!is_built(s))
    throw parameter_error(std::string(what),
                          name + " was not built into azimuth::compiled (built: " + built_list() +
                              "; CMake option AZIMUTH_DISPATCH_ISAS)");
  if (!cpu_supports(s))
    throw parameter_error(std::string(what),
                          "this CPU lacks " +
                              std::string(s == instruction_set::avx2
                                              ? "AVX2 or FMA"
                                              : "one of AVX-512 F, CD, DQ, BW, VL, AVX2, FMA") +
                              ", which the " + name + " kernels need");
  return built_variant(s);
}

const vd::kernel_variant* best_variant() {
  for (instruction_set s : {instruction_set::avx512, instruction_set::avx2})
    if (is_built(s) && cpu_supports(s)) return built_variant(s);
  return built_variant(instruction_set::baseline);
}

std::atomic<const vd::kernel_variant*> active{nullptr};
std::mutex choice_mutex;

}  // namespace

std::vector<instruction_set> built_instruction_sets() {
  std::vector<instruction_set> v;
  for (instruction_set s :
       {instruction_set::baseline, instruction_set::avx2, instruction_set::avx512})
    if (is_built(s)) v.push_back(s);
  return v;
}

bool cpu_supports(instruction_set s) noexcept {
  if (s == instruction_set::baseline) return true;
#if defined(__x86_64__) || defined(__i386__)
  __builtin_cpu_init();  // idempotent; needed if called from a static constructor
  const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  if (s == instruction_set::avx2) return avx2;
  if (s == instruction_set::avx512)
    return avx2 && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512cd") &&
           __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512bw") &&
           __builtin_cpu_supports("avx512vl");
#endif
  return false;
}

instruction_set active_instruction_set() {
  return vd::active_variant().isa;
}

std::string_view active_architecture() {
  return vd::active_variant().architecture;
}

void select_instruction_set(instruction_set s) {
  const vd::kernel_variant* v = checked_variant(s, "select_instruction_set");
  const std::lock_guard<std::mutex> lock(choice_mutex);
  active.store(v, std::memory_order_release);
}

void select_best_instruction_set() {
  const std::lock_guard<std::mutex> lock(choice_mutex);
  active.store(best_variant(), std::memory_order_release);
}

}  // namespace azimuth::vpm

namespace azimuth::detail::vpm_dispatch {

const kernel_variant& active_variant() {
  if (const kernel_variant* v = vpm::active.load(std::memory_order_acquire)) return *v;
  const std::lock_guard<std::mutex> lock(vpm::choice_mutex);
  if (const kernel_variant* v = vpm::active.load(std::memory_order_relaxed)) return *v;
  // first use: AZIMUTH_VPM_ISA if set and not empty, else the widest supported
  const char* env = std::getenv("AZIMUTH_VPM_ISA");
  const kernel_variant* v =
      (env && *env) ? vpm::checked_variant(vpm::parse_instruction_set(env, "AZIMUTH_VPM_ISA"),
                                           "AZIMUTH_VPM_ISA")
                    : vpm::best_variant();
  vpm::active.store(v, std::memory_order_release);
  return *v;
}

}  // namespace azimuth::detail::vpm_dispatch
