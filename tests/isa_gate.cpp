// Runs a test only on a CPU with the given instruction set; else exits 77, which ctest reports as
// a skip (SKIP_RETURN_CODE): isa_gate <baseline|avx2|avx512> <program> [arguments...].
//
// A separate process, compiled for the baseline target: a test built with -mavx2 or -mavx512*
// may execute such instructions before its main (static constructors), and a test of the
// precompiled variants must not ask the library it tests what the CPU supports.
#include <unistd.h>

#include <cstdio>
#include <string>

namespace {

/// What the CPU lacks of isa ("" when it runs it), from CPUID (__builtin_cpu_supports, which also
/// checks that the OS saves the AVX and AVX-512 registers).
std::string missing(const std::string& isa) {
  if (isa == "baseline") return "";
#if defined(__x86_64__) || defined(__i386__)
  __builtin_cpu_init();
  std::string m;
  auto need = [&m](bool has, const char* name) {
    if (!has) m += (m.empty() ? "" : ", ") + std::string(name);
  };
  if (isa == "avx2" || isa == "avx512") {
    need(__builtin_cpu_supports("avx2"), "AVX2");
    need(__builtin_cpu_supports("fma"), "FMA");
  }
  if (isa == "avx512") {
    need(__builtin_cpu_supports("avx512f"), "AVX-512F");
    need(__builtin_cpu_supports("avx512cd"), "AVX-512CD");
    need(__builtin_cpu_supports("avx512dq"), "AVX-512DQ");
    need(__builtin_cpu_supports("avx512bw"), "AVX-512BW");
    need(__builtin_cpu_supports("avx512vl"), "AVX-512VL");
  }
  if (isa == "avx2" || isa == "avx512") return m;
#endif
  return "the instruction set '" + isa + "' (unknown to isa_gate, or not x86)";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: isa_gate <baseline|avx2|avx512> <program> [arguments...]\n");
    return 2;
  }
  const std::string m = missing(argv[1]);
  if (!m.empty()) {
    std::printf("skipped: this CPU lacks %s (needed by %s for %s)\n", m.c_str(), argv[2], argv[1]);
    return 77;
  }
  std::fflush(stdout);
  execv(argv[2], argv + 2);
  std::perror("isa_gate: execv");
  return 2;
}
