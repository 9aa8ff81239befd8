// Consumer of the compiled component: azimuth::compiled runs the particle kernels precompiled for
// the instruction set chosen at run time (the widest the CPU has, or AZIMUTH_VPM_ISA), without
// compiling them here, and they agree with the scalar reference compiled here. `consumer ISA`
// also checks that ISA is the one running.
#include <azimuth/wake/vortex_particles/dispatch.hpp>
#include <azimuth/wake/vortex_particles/induction_reference.hpp>
#include <azimuth/wake/vortex_particles/induction_simd.hpp>
#include <azimuth/wake/vortex_particles/treecode.hpp>

// azimuth::compiled imposes no OpenMP flags either (the kernels' threads follow the caller: a
// serial unit gets serial kernels)
#ifdef _OPENMP
#error "azimuth::compiled imposed OpenMP (-fopenmp) on its consumer"
#endif

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  using namespace azimuth;
  static_assert(vpm::kernels_dispatched, "azimuth::compiled must turn the dispatch on");
  const std::size_t n = 3000;
  std::vector<float> x(n), y(n), z(n), ax(n), ay(n), az(n), s(n);
  unsigned v = 12345u;
  auto next = [&v] {
    v = v * 1103515245u + 12345u;
    return float((v >> 8) & 0xFFFF) / 65536.0f;
  };
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = next();
    y[i] = next();
    z[i] = next();
    ax[i] = next() - 0.5f;
    ay[i] = next() - 0.5f;
    az[i] = next() - 0.5f;
    s[i] = 0.02f + 0.01f * next();
  }
  const vpm::source_view<float> src{x.data(),  y.data(),  z.data(), ax.data(),
                                    ay.data(), az.data(), s.data(), n};
  const vpm::target_view<float> tgt{x.data(), y.data(), z.data(), s.data(), n};
  vpm::induction_options opt;
  opt.self = true;
  std::vector<float> u(3 * n), t(3 * n);
  std::vector<double> r(3 * n);
  vpm::induce_simd<vpm::winckelmans_leonard, float>(
      src, tgt, vpm::induced_view<float>{u.data(), u.data() + n, u.data() + 2 * n, {}}, opt);
  vpm::induce_tree<vpm::winckelmans_leonard, float>(
      src, tgt, vpm::induced_view<float>{t.data(), t.data() + n, t.data() + 2 * n, {}}, opt);
  vpm::induce_reference<vpm::winckelmans_leonard>(
      src, tgt, vpm::induced_view<double>{r.data(), r.data() + n, r.data() + 2 * n, {}}, opt);
  double e_direct = 0, e_tree = 0, scale = 0;
  for (std::size_t i = 0; i < 3 * n; ++i) {
    e_direct = std::max(e_direct, std::abs(double(u[i]) - r[i]));
    e_tree = std::max(e_tree, std::abs(double(t[i]) - r[i]));
    scale = std::max(scale, std::abs(r[i]));
  }
  std::string built;
  for (vpm::instruction_set i : vpm::built_instruction_sets())
    built += std::string(built.empty() ? "" : ",") + std::string(vpm::instruction_set_name(i));
  std::printf("consumer (compiled): kernels %s (%s), built %s; error direct %.2g, tree %.2g\n",
              std::string(vpm::instruction_set_name(vpm::active_instruction_set())).c_str(),
              std::string(vpm::active_architecture()).c_str(), built.c_str(), e_direct / scale,
              e_tree / scale);
  // an expected instruction set as the argument (the packaging test that forces one)
  const bool isa_ok =
      argc < 2 || vpm::active_instruction_set() == vpm::parse_instruction_set(argv[1]);
  return isa_ok && e_direct / scale < 1e-5 && e_tree / scale < 1e-3 ? 0 : 1;
}
