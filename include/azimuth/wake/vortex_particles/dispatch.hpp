// Run-time choice of the instruction set of the particle kernels precompiled in azimuth::compiled.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "azimuth/core/error.hpp"

namespace azimuth::vpm {

/// Instruction sets for which azimuth::compiled precompiles the particle kernels (the CMake
/// option AZIMUTH_DISPATCH_ISAS chooses the ones beside the baseline; docs/building.md).
enum class instruction_set {
  baseline,  ///< the compiler's default target (x86-64: SSE2), always built
  avx2,      ///< AVX2 + FMA (-mavx2 -mfma)
  avx512,    ///< AVX-512 F, CD, DQ, BW and VL, with AVX2 and FMA
};

/// "baseline", "avx2" or "avx512" (the spelling of AZIMUTH_VPM_ISA and of the CMake option).
constexpr std::string_view instruction_set_name(instruction_set s) noexcept {
  switch (s) {
    case instruction_set::avx2:
      return "avx2";
    case instruction_set::avx512:
      return "avx512";
    default:
      return "baseline";
  }
}

/// The instruction set of a name ("baseline", "avx2", "avx512"); throws parameter_error naming
/// `what` (e.g. the environment variable it came from) for any other string.
inline instruction_set parse_instruction_set(std::string_view s,
                                             std::string_view what = "instruction_set") {
  for (instruction_set i :
       {instruction_set::baseline, instruction_set::avx2, instruction_set::avx512})
    if (s == instruction_set_name(i)) return i;
  throw parameter_error(std::string(what), "unknown instruction set '" + std::string(s) +
                                               "' (known: baseline, avx2, avx512)");
}

/// True when this translation unit's calls of induce_simd and induce_tree (and so of
/// simd_evaluator, tree_evaluator, field_integrator and the free wake) run the kernels
/// precompiled in azimuth::compiled, for the instruction set chosen at run time: the kernels of
/// kernels.hpp, float and double (output in the field's scalar), velocity and gradient, with the
/// default simd_tuning. Linking azimuth::compiled defines AZIMUTH_VPM_DISPATCH; other kernels,
/// tunings and output types compile in the caller's unit for its own instruction set.
inline constexpr bool kernels_dispatched =
#if defined(AZIMUTH_VPM_DISPATCH)
    true;
#else
    false;
#endif

// --- defined in azimuth::compiled (src/vpm/dispatch.cpp) ---------------------------------------

/// The instruction sets azimuth::compiled holds the kernels for, baseline first.
std::vector<instruction_set> built_instruction_sets();

/// Whether this CPU and its operating system run code of instruction set s (CPUID through
/// __builtin_cpu_supports, which also checks that the OS saves the AVX / AVX-512 registers).
bool cpu_supports(instruction_set s) noexcept;

/// The instruction set the dispatched kernels run. Chosen once, at the first call of a kernel or
/// of this function: the one named by the environment variable AZIMUTH_VPM_ISA if set and not
/// empty (throws parameter_error if it is unknown, not built or not supported by this CPU), else
/// the widest one built that this CPU supports. select_instruction_set changes it.
instruction_set active_instruction_set();

/// The xsimd architecture the active kernels were compiled for ("sse2", "fma3<avx2>",
/// "avx512bw", ...): the name reported by the precompiled variant itself.
std::string_view active_architecture();

/// Runs the dispatched kernels with instruction set s from the next call on (for tests and
/// comparisons). Throws parameter_error if s is not built or this CPU lacks it; the active set is
/// then unchanged. Thread-safe; a call already running finishes on the set it started with.
void select_instruction_set(instruction_set s);

/// Back to the automatic choice: the widest instruction set built that this CPU supports
/// (AZIMUTH_VPM_ISA is not read again).
void select_best_instruction_set();

}  // namespace azimuth::vpm
