// Treecode against the direct sum: accuracy on random, ring and rotor-wake fields, convergence in
// theta and order, theta = 0, thread independence, coincident and outlying particles, kernels.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "azimuth/detail/config.hpp"
#include "azimuth/wake/vortex_particles/induction_simd.hpp"
#include "azimuth/wake/vortex_particles/treecode.hpp"
#include "vpm_test_fields.hpp"

using namespace azimuth::vpm;
using namespace vpm_test;

namespace {

constexpr double pi = std::numbers::pi;

/// A thick vortex ring (radius 1, core radius 0.15): particles on circles filling the core
/// cross-section, alpha = Gamma dl e_theta (Gamma per circle from a Gaussian vorticity profile).
field ring_field(int circles_r, int per_circle) {
  field f;
  const double a = 0.15;
  for (int ir = 0; ir < circles_r; ++ir) {
    const double rho = a * (ir + 0.5) / circles_r;
    const int nphi = 4 + 6 * ir;
    for (int ip = 0; ip < nphi; ++ip) {
      const double phi = 2 * pi * (ip + 0.5 * ir) / nphi;
      const double rr = 1.0 + rho * std::cos(phi), zz = rho * std::sin(phi);
      const double gam = std::exp(-rho * rho / (a * a)) * rho / nphi;
      for (int k = 0; k < per_circle; ++k) {
        const double th = 2 * pi * (k + 0.3 * ip) / per_circle;
        const double dl = 2 * pi * rr / per_circle;
        f.add(rr * std::cos(th), rr * std::sin(th), zz, -std::sin(th) * gam * dl,
              std::cos(th) * gam * dl, 0.0, 2.0 * dl);
      }
    }
  }
  return f;
}

/// A rotor-wake-like field: 3 helical tip vortices (radius 1 contracting to 0.8, pitch 0.25
/// per revolution, 3 revolutions) with a root vortex of opposite circulation on the axis,
/// particles every ds along the filaments, cores 1.5 ds growing with wake age.
field helix_field(double ds) {
  field f;
  const int blades = 3;
  const double turns = 3, pitch = 0.25, gamma = 1.0;
  for (int b = 0; b < blades; ++b) {
    const double psi0 = 2 * pi * b / blades;
    double t = 0;
    while (t < 2 * pi * turns) {
      const double r = 0.8 + 0.2 * std::exp(-t / 3.0);
      const double dr = -0.2 / 3.0 * std::exp(-t / 3.0);
      // position and tangent d/dt
      const double c = std::cos(psi0 + t), s = std::sin(psi0 + t);
      const double px = r * c, py = r * s, pz = -pitch * t / (2 * pi);
      const double tx = dr * c - r * s, ty = dr * s + r * c, tz = -pitch / (2 * pi);
      const double tn = std::sqrt(tx * tx + ty * ty + tz * tz);
      const double dt = ds / tn;
      f.add(px, py, pz, gamma * tx / tn * ds, gamma * ty / tn * ds, gamma * tz / tn * ds,
            1.5 * ds * (1 + 0.1 * t));
      t += dt;
    }
  }
  for (double z = 0; z > -pitch * turns; z -= ds)
    f.add(0.0, 0.0, z, 0.0, 0.0, blades * gamma * ds, 3 * ds);
  return f;
}

struct comparison {
  double velocity = 0, gradient = 0;
  tree_stats stats;
};

/// The direct SIMD sum in double of the self-induction of f (with the gradient): the reference.
template <class Kernel>
output<double> direct_self(const field& f, bool sym = false) {
  const buffers<double> bd(f);
  induction_options opt;
  opt.self = true;
  opt.symmetric_core = sym;
  output<double> d(f.size(), true);
  induce_simd<Kernel, double, double>(bd.src(), bd.tgt(), d.view(), opt);
  return d;
}

/// Tree (scalar S) self-induction of f, with the gradient, against the reference ref (computed
/// by direct_self on the same input, f rounded to S).
template <class Kernel, class S>
comparison compare_self(const field& f, const output<double>& ref, const tree_params& p,
                        bool sym = false, int threads = 2) {
  const buffers<S> bs(f);
  induction_options opt;
  opt.self = true;
  opt.symmetric_core = sym;
  opt.threads = threads;
  output<S> t(f.size(), true);
  tree_workspace<S> ws;
  induce_tree<Kernel, S, S>(bs.src(), bs.tgt(), t.view(), opt, p, ws);
  REQUIRE(all_finite(t));
  return {rel_rms(t, ref, 0, 3), rel_rms(t, ref, 3, 12), ws.stats};
}

/// Points of a cubic lattice with spacing 1/m, jittered by up to 0.3 spacing (no close pairs),
/// random strengths.
field lattice_field(int m, unsigned seed) {
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> u(-0.3, 0.3), a(-1, 1);
  field f;
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j)
      for (int k = 0; k < m; ++k)
        f.add((i + 0.5 + u(g)) / m, (j + 0.5 + u(g)) / m, (k + 0.5 + u(g)) / m, a(g), a(g), a(g),
              0.5 / m);
  return f;
}

}  // namespace

TEST_CASE("tree velocity error is below 1e-4 at the default setting", "[tree]") {
  const tree_params p;  // the defaults
  struct named {
    std::string name;
    field f;
  };
  const std::vector<named> fields = {
      {"random, sigma = 0.5 h", random_field(sized(6000), 0.5, 1)},
      // not scaled: at 2000 particles rho_c sigma = 8.1 x 1.3 h spans the whole field
      {"random, sigma = 1.3 h", random_field(6000, 1.3, 2)},
      // cores 2 dl: 120 particles per circle keep rho_c sigma below the ring's radius
      {"thick ring", ring_field(sanitized ? 2 : 4, 120)},
      {"rotor wake (helices)", helix_field(sanitized ? 0.036 : 0.012)}};
  for (const auto& nf : fields) {
    // the float tree and the double reference see the same (float-rounded) input
    const field f = nf.f.rounded<float>();
    const output<double> ref = direct_self<winckelmans_leonard>(f);
    const comparison cf = compare_self<winckelmans_leonard, float>(f, ref, p);
    const comparison cd = compare_self<winckelmans_leonard, double>(f, ref, p);
    WARN(nf.name << " (N = " << nf.f.size() << "): velocity rel. RMS error float " << cf.velocity
                 << ", double " << cd.velocity << "; gradient float " << cf.gradient << ", double "
                 << cd.gradient << "; M2L " << cd.stats.m2l << ", near pairs / N "
                 << cd.stats.near_pairs / double(nf.f.size()));
    CHECK(cd.stats.m2l > 0);  // the far field is in use
    CHECK(cf.velocity < 1e-4);
    CHECK(cd.velocity < 1e-4);
    // gradient: bounded (its expansion has the same degree as the velocity's)
    CHECK(cf.gradient < 2e-4);
    CHECK(cd.gradient < 2e-4);
  }
}

TEST_CASE("tree error decreases as theta shrinks and as the order grows", "[tree]") {
  // singular kernel (no regularization: the far field is exact up to the expansion) on a
  // jittered lattice (no close pairs, so the near field does not dominate the norm)
  const field f = lattice_field(sanitized ? 11 : 16, 3);
  const output<double> ref = direct_self<singular>(f);
  double last = 1;
  for (double theta : {0.75, 0.6, 0.45, 0.3}) {
    tree_params p;
    p.theta = theta;
    p.order = 4;
    const comparison c = compare_self<singular, double>(f, ref, p);
    WARN("singular kernel, lattice, order 4, theta " << theta << ": velocity " << c.velocity
                                                     << ", gradient " << c.gradient);
    CHECK(c.stats.m2l > 0);
    CHECK(c.velocity < 0.7 * last);
    last = c.velocity;
  }
  last = 1;
  for (int order : {2, 3, 5, 7}) {
    tree_params p;
    p.theta = 0.6;
    p.order = order;
    const comparison c = compare_self<singular, double>(f, ref, p);
    WARN("singular kernel, lattice, theta 0.6, order " << order << ": velocity " << c.velocity
                                                       << ", gradient " << c.gradient);
    CHECK(c.stats.m2l > 0);
    CHECK(c.velocity < 0.6 * last);
    last = c.velocity;
  }
}

TEST_CASE("tree at theta = 0 is the direct sum", "[tree]") {
  const field f = random_field(sized(3000), 1.0, 4).rounded<float>();
  const output<double> ref = direct_self<winckelmans_leonard>(f);
  tree_params p;
  p.theta = 0;
  const comparison cd = compare_self<winckelmans_leonard, double>(f, ref, p);
  CHECK(cd.stats.m2l == 0);
  CHECK(cd.velocity < 1e-13);
  CHECK(cd.gradient < 1e-13);
  const comparison cf = compare_self<winckelmans_leonard, float>(f, ref, p);
  CHECK(cf.stats.m2l == 0);
  CHECK(cf.velocity < 2e-6);  // float round-off of the direct kernel
  CHECK(cf.gradient < 2e-6);
}

TEMPLATE_TEST_CASE("tree results do not depend on the thread count", "[tree]", float, double) {
  const field f = random_field(sized(6000), 1.0, 5).rounded<TestType>();
  const buffers<TestType> b(f);
  for (bool grad : {true, false}) {
    output<TestType> o1(f.size(), grad), o2(f.size(), grad);
    induction_options opt;
    opt.self = true;
    tree_workspace<TestType> ws;
    opt.threads = 1;
    induce_tree<winckelmans_leonard, TestType, TestType>(b.src(), b.tgt(), o1.view(), opt, {}, ws);
    opt.threads = 2;
    induce_tree<winckelmans_leonard, TestType, TestType>(b.src(), b.tgt(), o2.view(), opt, {}, ws);
    CHECK(ws.stats.m2l > 0);
    CHECK(o1.data == o2.data);  // bitwise
  }
}

TEST_CASE("coincident and far-outlying particles do not blow up the tree", "[tree]") {
  field f = random_field(sized(3000), 1.0, 6);
  // 400 particles on one point (with different strengths), a tight cluster of small cores, and
  // one particle 1e6 core sizes away
  std::mt19937_64 g(7);
  std::uniform_real_distribution<double> a(-1, 1);
  for (int i = 0; i < 400; ++i) f.add(0.25, 0.5, 0.75, a(g), a(g), a(g), 0.05);
  // (cores of 1e-4: the float kernel's q^-7/2 overflows below ~1e-5 m, tree or not)
  for (int i = 0; i < 200; ++i)
    f.add(0.6 + 1e-5 * a(g), 0.4 + 1e-5 * a(g), 0.3, a(g), a(g), a(g), 1e-4);
  const double sigma = f.s[0];
  f.add(1e6 * sigma, -0.5e6 * sigma, 0.2e6 * sigma, 1.0, 0.5, -0.2, sigma);
  f = f.rounded<float>();
  for (const bool sym : {false, true}) {
    const output<double> ref = direct_self<winckelmans_leonard>(f, sym);
    const comparison cd = compare_self<winckelmans_leonard, double>(f, ref, tree_params{}, sym);
    const comparison cf = compare_self<winckelmans_leonard, float>(f, ref, tree_params{}, sym);
    INFO("sym " << sym << ": double " << cd.velocity << " / " << cd.gradient << ", float "
                << cf.velocity << " / " << cf.gradient);
    CHECK(cd.stats.m2l > 0);
    CHECK(cd.velocity < 1e-4);
    CHECK(cf.velocity < 1e-4);
    CHECK(cd.gradient < 2e-4);
    CHECK(cf.gradient < 2e-4);
  }
}

TEST_CASE("tree parameters are validated", "[tree]") {
  const field f = random_field(100, 1.0, 10);
  const buffers<double> b(f);
  output<double> o(f.size(), false);
  auto run = [&](tree_params p) {
    induce_tree<winckelmans_leonard, double, double>(b.src(), b.tgt(), o.view(), {}, p);
  };
  auto member = [&](tree_params p) {
    try {
      run(p);
    } catch (const azimuth::parameter_error& e) {
      return e.parameter();
    }
    return std::string("none");
  };
  tree_params p;
  p.theta = 1.0;
  CHECK(member(p) == "tree_params.theta");
  p = {};
  p.theta = -0.1;
  CHECK(member(p) == "tree_params.theta");
  p = {};
  p.order = 1;
  CHECK(member(p) == "tree_params.order");
  p = {};
  p.leaf_size = 0;
  CHECK(member(p) == "tree_params.leaf_size");
  p = {};
  p.regularization_tolerance = 0;
  CHECK(member(p) == "tree_params.regularization_tolerance");
  CHECK(member(tree_params{}) == "none");
  // self with a target count that differs from the sources
  induction_options opt;
  opt.self = true;
  output<double> small(10, false);
  const target_view<double> t10{b.x.data(), b.y.data(), b.z.data(), b.s.data(), 10};
  CHECK_THROWS_AS(
      (induce_tree<winckelmans_leonard, double, double>(b.src(), t10, small.view(), opt)),
      azimuth::parameter_error);
}

TEST_CASE("far-field switch distance of each kernel", "[tree]") {
  // rho_c from the tolerance on the estimated error of the singular far field: the singular
  // kernel needs none, the Gaussian (exponential tail) the least, Rosenhead-Moore (1/rho^2
  // tail) the most; a tighter tolerance moves every rho_c out.
  const double wl = detail::far_field_rho<winckelmans_leonard>(5e-5);
  const double ga = detail::far_field_rho<gaussian>(5e-5);
  const double rm = detail::far_field_rho<rosenhead_moore>(5e-5);
  CHECK(detail::far_field_rho<singular>(5e-5) == 0.0);
  CHECK(ga < wl);
  CHECK(wl < rm);
  CHECK(detail::far_field_rho<winckelmans_leonard>(1e-6) > wl);
  // Winckelmans-Leonard: 1 - g ~ 15/8 rho^-4 (test-side expansion of g), so the velocity estimate
  // e_u^2 ~ (15/8)^2 rho_c^-9 / 9 / I binds (the gradient's tail falls faster, rho^-11), and
  // rho_c scales like tol^(-2/9)
  const double w1 = detail::far_field_rho<winckelmans_leonard>(1e-4);
  const double w2 = detail::far_field_rho<winckelmans_leonard>(1e-6);
  CHECK(std::log(w2 / w1) / std::log(100.0) == Approx(2.0 / 9.0).epsilon(0.1));
}
