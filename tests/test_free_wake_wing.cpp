// The free vortex particle wake on a fixed wing: lift and induced drag against Prandtl's
// lifting-line theory (a Fourier-series solution written here), conservation of vorticity,
// no self-singular term at a section, and a run made unstable on purpose stopping with a
// diagnostic.
#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <cmath>

#include "azimuth_examples/wing.hpp"

using namespace azimuth;

namespace {

// Prandtl's monoplane equation for a wing of span b = 1 with section slope 2 pi:
// Gamma(theta) = 2 b V sum A_n sin(n theta), y = -b/2 cos(theta); collocation at N interior
// angles; CL = pi AR A_1, CDi = pi AR sum n A_n^2.
struct llt_result {
  double cl = 0, cdi = 0;
  double w_mid = 0;  ///< induced velocity at mid-span over the flight speed (negative: down)
};
llt_result lifting_line_theory(const wing::wing_case& w, int n = 80) {
  const double alpha = deg_to_rad(w.alpha_deg), b = w.span;
  Eigen::MatrixXd a(n, n);
  Eigen::VectorXd rhs = Eigen::VectorXd::Constant(n, alpha);
  for (int i = 0; i < n; ++i) {
    const double th = pi * (i + 1) / (n + 1), y = -0.5 * b * std::cos(th);
    const double c = w.chord(y);
    for (int k = 1; k <= n; ++k)
      a(i, k - 1) = std::sin(k * th) * (4 * b / (2 * pi * c) + k / std::sin(th));
  }
  const Eigen::VectorXd an = a.partialPivLu().solve(rhs);
  llt_result r;
  r.cl = pi * w.aspect_ratio * an[0];
  for (int k = 1; k <= n; ++k) {
    r.cdi += pi * w.aspect_ratio * k * sq(an[k - 1]);
    r.w_mid -= k * an[k - 1] * std::sin(k * pi / 2);  // sum n A_n sin(n theta) / sin(theta)
  }
  return r;
}

wing::wing_case base_case() {
  wing::wing_case w;
  w.stations = 32;
  w.steps_per_chord = 4;
  w.chords = 10;
  return w;
}

}  // namespace

TEST_CASE("free wake: a rectangular wing approaches lifting-line theory (AR 4 to 10)",
          "[free_wake][wing]") {
  for (double ar : {4.0, 6.0, 8.0, 10.0}) {
    auto w = base_case();
    w.aspect_ratio = ar;
    const auto ref = lifting_line_theory(w);
    const auto r = wing::run_wing(w, [](const auto&, const auto&, const auto&) {});
    INFO("AR " << ar << ": CL " << r.cl << " (LLT " << ref.cl << "), CDi " << r.cdi << " (LLT "
               << ref.cdi << ")");
    CHECK(r.cl == Approx(ref.cl).epsilon(0.02));
    CHECK(r.cdi == Approx(ref.cdi).epsilon(0.05));
    WARN("AR " << ar << ": CL error " << 100 * (r.cl / ref.cl - 1) << " %, CDi error "
               << 100 * (r.cdi / ref.cdi - 1) << " %");
  }
}

TEST_CASE("free wake: an elliptic wing approaches lifting-line theory", "[free_wake][wing]") {
  auto w = base_case();
  w.planform = "elliptic";
  w.aspect_ratio = 6;
  w.stations = 64;
  const auto ref = lifting_line_theory(w);
  // lifting-line theory of the elliptic wing in closed form: the Fourier solution reproduces it
  const double cl = 2 * pi * deg_to_rad(w.alpha_deg) / (1 + 2 / w.aspect_ratio);
  REQUIRE(ref.cl == Approx(cl).epsilon(1e-6));
  REQUIRE(ref.cdi == Approx(sq(cl) / (pi * w.aspect_ratio)).epsilon(1e-6));
  const auto r = wing::run_wing(w, [](const auto&, const auto&, const auto&) {});
  CHECK(r.cl == Approx(ref.cl).epsilon(0.02));
  CHECK(r.cdi == Approx(ref.cdi).epsilon(0.05));
  WARN("elliptic AR 6: CL error " << 100 * (r.cl / ref.cl - 1) << " %, CDi error "
                                  << 100 * (r.cdi / ref.cdi - 1) << " %");
}

TEST_CASE("free wake: bound plus shed vorticity stays zero for a started wing",
          "[free_wake][conservation]") {
  // Releasing a row moves vorticity from the attached near wake to the particles exactly; what
  // remains is the particles' stretching against the material stretching of the lines they
  // stand for: zero without stretching but for the back line's own O(dt) stretching (with RK3:
  // first order in dt), and small with transposed stretching and symmetric cores. With the
  // default AB2 the residual is smaller at 4 steps per chord but does not fall with dt (measured
  // 5.3e-5 and 9.5e-5 at 4 and 8; the back-line tracers added each step start without an AB2
  // history, which is the likely cause): only its bound is asserted.
  auto residual = [](vpm::stretching_scheme st, int spc,
                     vpm::time_scheme scheme = vpm::time_scheme::rk3) {
    auto w = base_case();
    w.aspect_ratio = 6;
    w.chords = 5;
    w.steps_per_chord = spc;
    w.wake.dynamics.stretching = st;
    w.wake.dynamics.integrator = scheme;
    double worst = 0, scale = 0;
    wing::run_wing<vpm::winckelmans_leonard, double>(
        w, [&](const auto&, const auto& wake, const rotor_snapshot& s) {
          using W = azimuth::wake::vortex_particles<vpm::winckelmans_leonard, double>;
          const vec3 total = W::total_vorticity(wake, s);
          double sum = 0;  // sum |alpha| of the particles: the scale of the shed vorticity
          for (std::size_t i = 0; i < wake.field.size(); ++i) sum += wake.field.alpha(i).norm();
          worst = std::max(worst, total.norm());
          scale = std::max(scale, sum);
        });
    REQUIRE(scale > 0);
    return worst / scale;
  };
  const double none4 = residual(vpm::stretching_scheme::none, 4);
  const double none8 = residual(vpm::stretching_scheme::none, 8);
  const double transposed = residual(vpm::stretching_scheme::transposed, 4);
  const double ab2_4 = residual(vpm::stretching_scheme::none, 4, vpm::time_scheme::ab2);
  const double ab2_8 = residual(vpm::stretching_scheme::none, 8, vpm::time_scheme::ab2);
  WARN("total vorticity / sum |alpha|, RK3: no stretching "
       << none4 << " (4 steps per chord), " << none8 << " (8); transposed " << transposed
       << "; AB2 (default), no stretching: " << ab2_4 << " (4), " << ab2_8 << " (8)");
  CHECK(none4 < 3e-4);
  CHECK(none8 < 0.7 * none4);  // first order in dt
  CHECK(transposed < 2e-3);
  CHECK(ab2_4 < 3e-4);
  CHECK(ab2_8 < 3e-4);
}

TEST_CASE("free wake: a section has no self-singular term and its downwash converges with dt",
          "[free_wake][near_wake]") {
  auto w = base_case();
  w.aspect_ratio = 6;
  w.chords = 5;
  const auto ref = lifting_line_theory(w);
  std::vector<double> downwash;
  for (int spc : {2, 4, 8, 16}) {
    w.steps_per_chord = spc;
    double wz = 0;
    wing::run_wing(w, [&](const auto&, const auto&, const rotor_snapshot& s) {
      const auto& loads = s.blades[0].loads;
      wz = 0.5 * (loads[loads.size() / 2 - 1].induced.z() + loads[loads.size() / 2].induced.z());
    });
    REQUIRE(std::isfinite(wz));
    downwash.push_back(wz / w.speed);
  }
  WARN("mid-span downwash / V " << downwash[0] << " " << downwash[1] << " " << downwash[2] << " "
                                << downwash[3] << " (lifting-line theory " << ref.w_mid << ")");
  // a self-singular term would grow as the step shrinks (the newest particles come closer):
  // instead the downwash settles, each halving of the step changing it less
  CHECK(std::abs(downwash[2] - downwash[1]) < std::abs(downwash[1] - downwash[0]));
  CHECK(std::abs(downwash[3] - downwash[2]) < std::abs(downwash[2] - downwash[1]));
  CHECK(std::abs(downwash[3] - downwash[2]) < 1e-3 * std::abs(ref.w_mid));
  // and it is the lifting-line downwash plus what the starting vortex, 5 chords behind, still
  // adds (a few percent): of the same sign and within 10 %
  for (double d : downwash) CHECK(d == Approx(ref.w_mid).epsilon(0.10));
  // the own bound segment contributes nothing at its station: it lies on the segment's line
  vpm::lifting_line l;
  const auto poses = wing::wing_poses(w);
  l.build(poses);
  for (std::size_t i = 0; i < poses.size(); ++i)
    CHECK(vpm::segment_velocity(poses[i].position, l.qc[i], l.qc[i + 1], 1.0, 0.0).norm() == 0.0);
}

TEST_CASE("free wake: a run made unstable on purpose stops naming the step and the particle",
          "[free_wake][guards]") {
  // Cores far below the particle spacing (overlap 1, a tiny spanwise floor) and classic
  // stretching with forward Euler at a large step: the rolled-up sheet's particles pass close to
  // each other and their strengths run away.
  auto w = base_case();
  w.aspect_ratio = 6;
  w.alpha_deg = 15;
  w.steps_per_chord = 1;
  w.chords = 200;
  w.wake.overlap = 1.0;
  w.wake.dynamics.stretching = vpm::stretching_scheme::classic;
  w.wake.dynamics.integrator = vpm::time_scheme::euler;
  w.wake.max_strength_growth = 20;
  try {
    wing::run_wing(w, [](const auto&, const auto&, const auto&) {});
    FAIL("the run did not stop");
  } catch (const divergence_error& e) {
    const std::string what = e.what();
    INFO(what);
    CHECK(what.find("step ") != std::string::npos);
    CHECK(what.find("particle ") != std::string::npos);
    CHECK(what.find("id ") != std::string::npos);
  }
}
