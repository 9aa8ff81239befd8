// Tests of wake::frozen: Glauert momentum inflow, the linear inflow laws, relaxation and losses.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <span>
#include <vector>

#include "azimuth/wake/frozen.hpp"

using namespace azimuth;
using namespace azimuth::wake;

namespace {

constexpr double rho = 1.225, radius = 2.0, omega = 30.0;

/// A snapshot of the test rotor with the given CT, advance ratio mu (air moving aft, +x_H) and
/// freestream inflow ratio lambda_fs (positive down).
rotor_snapshot snapshot(double ct, double mu = 0, double lambda_fs = 0, int nb = 4) {
  rotor_snapshot s;
  s.omega = omega;
  s.radius = radius;
  s.number_of_blades = nb;
  s.density = rho;
  const double vtip = omega * radius;
  s.freestream = vec3(mu * vtip, 0, -lambda_fs * vtip);
  s.thrust = ct * rho * pi * radius * radius * vtip * vtip;
  return s;
}

double residual(double li, double ct, double mu, double lfs) {
  return li - ct / (2 * std::sqrt(mu * mu + (lfs + li) * (lfs + li)));
}

double deg(double d) {
  return d * pi / 180;
}

}  // namespace

// A frozen wake with its state and workspace, used on its own (outside a rotor_solver): the
// model's calls with the state's values as accessors.
template <class Law>
struct frozen_run {
  frozen<Law> model;
  frozen_state st;
  typename frozen<Law>::workspace ws;
  frozen_run() = default;
  explicit frozen_run(const frozen_params& p) : model(p) {}
  void initialize(const rotor_snapshot& s) { model.initialize(st, ws, s); }
  void induced_velocity(const rotor_snapshot& s, std::span<const vec3> p, std::span<vec3> o) {
    model.induced_velocity(st, ws, s, p, o);
  }
  void advance(double dt, const rotor_snapshot& a, const rotor_snapshot& b) {
    model.advance(st, ws, dt, a, b);
  }
  double lambda_0() const { return st.lambda_0; }
  double lambda_target() const { return st.target; }
  double ct() const { return st.ct; }
  double kx() const { return st.kx; }
  double ky() const { return st.ky; }
  double chi() const { return st.chi; }
  double psi_wind() const { return st.psi_wind; }
  double inflow_ratio(double x, double psi) const { return model.inflow_ratio(st, x, psi); }
  double loss_factor(double x) const { return model.loss_factor(st, x); }
};

static_assert(wake_model<frozen<uniform>>);
static_assert(wake_model<frozen<drees>>);
static_assert(wake_model<frozen<coleman>>);
static_assert(wake_model<frozen<pitt_peters>>);
static_assert(wake_model<frozen<payne>>);
static_assert(wake_model<frozen<white_blake>>);
static_assert(wake_model<frozen<howlett>>);
static_assert(!frozen<drees>::circulation_coupled);

TEST_CASE("momentum inflow in hover is sqrt(CT/2)", "[inflow][momentum]") {
  for (double ct : {1e-6, 1e-4, 0.002, 0.005, 0.008, 0.012, 0.05}) {
    CHECK(momentum_inflow(ct, 0, 0) == Approx(std::sqrt(ct / 2)).epsilon(1e-13));
  }
  CHECK(momentum_inflow(0, 0, 0) == 0.0);
  CHECK(momentum_inflow(0, 0.2, 0.01) == 0.0);
}

TEST_CASE("momentum inflow in forward flight", "[inflow][momentum]") {
  SECTION("satisfies its implicit equation") {
    for (double ct : {0.002, 0.006, 0.01})
      for (double mu : {0.01, 0.05, 0.08, 0.15, 0.3, 0.5})
        for (double lfs : {-0.02, 0.0, 0.01, 0.05}) {
          const double li = momentum_inflow(ct, mu, lfs);
          INFO("ct " << ct << " mu " << mu << " lfs " << lfs << " li " << li);
          CHECK(li > 0);
          CHECK(std::abs(residual(li, ct, mu, lfs)) < 1e-14);
        }
  }
  SECTION("level disc (lambda_fs = 0): the closed-form quartic root") {
    // li^4 + mu^2 li^2 - CT^2/4 = 0  =>  li^2 = (-mu^2 + sqrt(mu^4 + CT^2)) / 2
    for (double ct : {0.004, 0.008})
      for (double mu : {0.02, 0.08, 0.2, 0.4}) {
        const double li2 = (-mu * mu + std::sqrt(std::pow(mu, 4) + ct * ct)) / 2;
        CHECK(momentum_inflow(ct, mu, 0) == Approx(std::sqrt(li2)).epsilon(1e-10));
      }
  }
  SECTION("high-speed limit lambda_i -> CT / (2 mu)") {
    const double ct = 0.008;
    for (double mu : {0.5, 1.0, 3.0}) {
      const double li = momentum_inflow(ct, mu, 0.0);
      const double rel = std::abs(li / (ct / (2 * mu)) - 1);
      CHECK(rel < 0.6 * std::pow(ct / (2 * mu * mu), 2));  // error ~ (li/mu)^2 / 2
    }
    CHECK(momentum_inflow(ct, 3.0, 0.0) == Approx(ct / 6.0).epsilon(1e-6));
  }
}

TEST_CASE("momentum inflow in axial climb and descent", "[inflow][momentum]") {
  for (double ct : {0.004, 0.008})
    for (double lc : {0.0, 0.01, 0.05, 0.2, 1.0}) {
      const double ref = -lc / 2 + std::sqrt(lc * lc / 4 + ct / 2);
      CHECK(momentum_inflow(ct, 0, lc) == Approx(ref).epsilon(1e-12));
    }
  SECTION("slow descent: the normal working state root (lambda > 0)") {
    const double ct = 0.008, lh = std::sqrt(ct / 2);
    for (double lc : {-0.5 * lh, -1.5 * lh, -3 * lh}) {
      const double li = momentum_inflow(ct, 0, lc);
      CHECK(li == Approx(-lc / 2 + std::sqrt(lc * lc / 4 + ct / 2)).epsilon(1e-12));
      CHECK(lc + li > 0);
    }
  }
  SECTION("fast descent in forward flight: windmill branch root") {
    const double ct = 0.008, mu = 0.1, lfs = -0.3;
    const double li = momentum_inflow(ct, mu, lfs);
    CHECK(std::abs(residual(li, ct, mu, lfs)) < 1e-14);
    CHECK(lfs + li < 0);
    CHECK(li > 0);
  }
}

TEST_CASE("momentum inflow with negative thrust is the mirror image", "[inflow][momentum]") {
  for (double mu : {0.0, 0.1})
    for (double lfs : {-0.02, 0.0, 0.03}) {
      const double li = momentum_inflow(-0.006, mu, lfs);
      CHECK(li == Approx(-momentum_inflow(0.006, mu, -lfs)).epsilon(1e-14));
      CHECK(li < 0);
      CHECK(std::abs(residual(li, -0.006, mu, lfs)) < 1e-14);
    }
}

TEST_CASE("momentum inflow rejects invalid arguments", "[inflow][momentum]") {
  CHECK_THROWS_AS(momentum_inflow(0.008, -0.1, 0), parameter_error);
  CHECK_THROWS_AS(momentum_inflow(NAN, 0.1, 0), parameter_error);
  CHECK_THROWS_AS(momentum_inflow(0.008, 0.1, INFINITY), parameter_error);
}

TEST_CASE("linear inflow laws against their published formulas", "[inflow][laws]") {
  const double mu = 0.12;
  for (double chi_deg : {5.0, 20.0, 45.0, 60.0, 75.0, 89.0}) {
    const double chi = deg(chi_deg);
    const double lambda = mu / std::tan(chi);
    const skew_state s = skew_state::from(mu, lambda);
    INFO("chi = " << chi_deg << " deg");
    REQUIRE(s.chi == Approx(chi).epsilon(1e-14));

    CHECK(uniform{}.coefficients(s).kx == 0.0);
    CHECK(uniform{}.coefficients(s).ky == 0.0);

    const linear_inflow d = drees{}.coefficients(s);
    CHECK(d.kx ==
          Approx(4.0 / 3.0 * (1 - std::cos(chi) - 1.8 * mu * mu) / std::sin(chi)).epsilon(1e-12));
    CHECK(d.ky == Approx(-2 * mu).epsilon(1e-15));

    CHECK(coleman{}.coefficients(s).kx == Approx(std::tan(chi / 2)).epsilon(1e-14));
    CHECK(pitt_peters{}.coefficients(s).kx ==
          Approx(15 * pi / 32 * std::tan(chi / 2)).epsilon(1e-14));
    CHECK(pitt_peters{15 * pi / 23}.coefficients(s).kx ==
          Approx(15 * pi / 23 * std::tan(chi / 2)).epsilon(1e-14));
    CHECK(payne{}.coefficients(s).kx ==
          Approx(4.0 / 3.0 * mu / (1.2 * lambda + mu)).epsilon(1e-12));
    CHECK(white_blake{}.coefficients(s).kx ==
          Approx(std::sqrt(2.0) * std::sin(chi)).epsilon(1e-14));
    CHECK(howlett{}.coefficients(s).kx == Approx(std::pow(std::sin(chi), 2)).epsilon(1e-14));
    for (double ky : {coleman{}.coefficients(s).ky, pitt_peters{}.coefficients(s).ky,
                      payne{}.coefficients(s).ky, white_blake{}.coefficients(s).ky,
                      howlett{}.coefficients(s).ky})
      CHECK(ky == 0.0);
  }
}

TEST_CASE("linear inflow laws in the limits mu -> 0 and lambda -> 0", "[inflow][laws]") {
  SECTION("hover: no gradients, no NaN") {
    for (double lambda : {0.0, 0.05, -0.05}) {
      const skew_state s = skew_state::from(0, lambda);
      CHECK(s.chi == 0.0);
      CHECK(drees{}.coefficients(s).kx == 0.0);
      CHECK(drees{}.coefficients(s).ky == 0.0);
      CHECK(coleman{}.coefficients(s).kx == 0.0);
      CHECK(pitt_peters{}.coefficients(s).kx == 0.0);
      CHECK(payne{}.coefficients(s).kx == 0.0);
      CHECK(white_blake{}.coefficients(s).kx == 0.0);
      CHECK(howlett{}.coefficients(s).kx == 0.0);
    }
    // Small mu: Drees kx ~ 4/3 (mu / (2 lambda) - 1.8 mu lambda), continuous at 0.
    const double mu = 1e-9, lambda = 0.05;
    CHECK(drees{}.coefficients(skew_state::from(mu, lambda)).kx ==
          Approx(4.0 / 3.0 * (mu / (2 * lambda) - 1.8 * mu * lambda)).epsilon(1e-9));
  }
  SECTION("edgewise flow: chi = 90 deg") {
    const double mu = 0.2;
    const skew_state s = skew_state::from(mu, 0);
    CHECK(s.chi == Approx(pi / 2));
    CHECK(drees{}.coefficients(s).kx == Approx(4.0 / 3.0 * (1 - 1.8 * mu * mu)));
    CHECK(coleman{}.coefficients(s).kx == Approx(1.0));
    CHECK(payne{}.coefficients(s).kx == Approx(4.0 / 3.0));
    CHECK(white_blake{}.coefficients(s).kx == Approx(std::sqrt(2.0)));
    CHECK(howlett{}.coefficients(s).kx == Approx(1.0));
  }
  SECTION("upflow (lambda < 0) mirrors the skew about the disc") {
    const skew_state up = skew_state::from(0.1, -0.04), down = skew_state::from(0.1, 0.04);
    CHECK(up.chi == Approx(down.chi));
    CHECK(payne{}.coefficients(up).kx == Approx(payne{}.coefficients(down).kx));
  }
  CHECK_THROWS_AS(skew_state::from(-0.1, 0.05), parameter_error);
}

TEST_CASE("frozen<uniform> in hover: momentum inflow everywhere, clamped outside the disc",
          "[inflow][frozen]") {
  const double ct = 0.006;
  frozen_run<uniform> w;
  const rotor_snapshot s = snapshot(ct);
  w.initialize(s);
  CHECK(w.ct() == Approx(ct).epsilon(1e-14));
  CHECK(w.lambda_0() == Approx(std::sqrt(ct / 2)).epsilon(1e-13));
  CHECK(w.kx() == 0.0);
  CHECK(w.ky() == 0.0);
  const std::vector<vec3> pts = {vec3(0, 0, 0), vec3(1, 0.3, 0), vec3(-0.5, -1.2, 0.4),
                                 vec3(0, 2 * radius, 0)};
  std::vector<vec3> out(pts.size());
  w.induced_velocity(s, pts, out);
  for (const vec3& v : out) {
    CHECK(v.x() == 0.0);
    CHECK(v.y() == 0.0);
    CHECK(v.z() == Approx(-std::sqrt(ct / 2) * omega * radius).epsilon(1e-13));
  }
}

TEST_CASE("frozen<drees> at a Harris-like mu = 0.08", "[inflow][frozen]") {
  // Harris's model rotor (NASA CR-2008) at mu = 0.08 with CT ~ 0.008 and a small forward shaft
  // tilt: the skew angle is near 60 deg.
  const double ct = 0.008, mu = 0.08, lfs = mu * std::tan(deg(1.0));
  frozen_run<drees> w;
  const rotor_snapshot s = snapshot(ct, mu, lfs);
  w.initialize(s);
  const double li = w.lambda_0();
  CHECK(std::abs(residual(li, ct, mu, lfs)) < 1e-14);
  const double lambda = lfs + li;
  const double chi = std::atan(mu / lambda);
  CHECK(w.chi() == Approx(chi).epsilon(1e-13));
  CHECK(rad_to_deg(chi) > 55);
  CHECK(rad_to_deg(chi) < 70);
  const double kx_ref = 4.0 / 3.0 * (1 - std::cos(chi) - 1.8 * mu * mu) / std::sin(chi);
  CHECK(w.kx() == Approx(kx_ref).epsilon(1e-12));
  CHECK(w.ky() == Approx(-2 * mu).epsilon(1e-14));
  // Drees's kx over chi = 60..70 deg at mu = 0.08 is 0.75..0.92.
  CHECK(w.kx() > 0.70);
  CHECK(w.kx() < 0.95);

  SECTION("sign: more inflow aft (psi = 0) than forward (psi = 180), less on the advancing side") {
    const std::vector<vec3> pts = {vec3(radius, 0, 0), vec3(-radius, 0, 0), vec3(0, radius, 0),
                                   vec3(0, -radius, 0)};
    std::vector<vec3> out(pts.size());
    w.induced_velocity(s, pts, out);
    const double vtip = omega * radius;
    CHECK(out[0].z() < out[1].z());  // more downward at the rear
    CHECK(out[0].z() == Approx(-li * (1 + kx_ref) * vtip).epsilon(1e-12));
    CHECK(out[1].z() == Approx(-li * (1 - kx_ref) * vtip).epsilon(1e-12));
    CHECK(out[2].z() == Approx(-li * (1 - 2 * mu) * vtip).epsilon(1e-12));  // advancing
    CHECK(out[3].z() == Approx(-li * (1 + 2 * mu) * vtip).epsilon(1e-12));  // retreating
    CHECK(w.inflow_ratio(1.0, 0.0) == Approx(li * (1 + kx_ref)).epsilon(1e-12));
    CHECK(w.inflow_ratio(0.5, pi) == Approx(li * (1 - 0.5 * kx_ref)).epsilon(1e-12));
  }
  SECTION("sideslip: the law's axes follow the in-plane wind") {
    rotor_snapshot side = s;
    side.freestream = vec3(0, mu * omega * radius, -lfs * omega * radius);  // wind toward +y
    frozen_run<drees> ws;
    ws.initialize(side);
    CHECK(ws.psi_wind() == Approx(pi / 2));
    CHECK(ws.inflow_ratio(1.0, pi / 2) == Approx(w.inflow_ratio(1.0, 0.0)).epsilon(1e-12));
    CHECK(ws.inflow_ratio(0.7, pi) == Approx(w.inflow_ratio(0.7, pi / 2)).epsilon(1e-12));
  }
}

TEST_CASE("frozen relaxation: exact first-order lag toward the momentum value",
          "[inflow][frozen]") {
  const double ct = 0.007, mu = 0.1, lfs = 0.005;
  frozen_params p;
  p.initial_from_thrust = false;
  p.fixed_lambda_i = 0.0;
  p.relaxation_revs = 0.5;
  frozen_run<pitt_peters> w(p);
  const rotor_snapshot s = snapshot(ct, mu, lfs);
  w.initialize(s);
  CHECK(w.lambda_0() == 0.0);
  const double target = momentum_inflow(ct, mu, lfs);
  const double tau = 0.5 * 2 * pi / omega;
  const double dt = 2 * pi / omega / 72;  // 5 deg of azimuth
  double t = 0;
  for (int n = 1; n <= 720; ++n) {
    const double prev_err = w.lambda_0() - target;
    w.advance(dt, s, s);
    t += dt;
    const double err = w.lambda_0() - target;
    if (n % 36 == 0) {
      INFO("step " << n);
      CHECK(err == Approx(-target * std::exp(-t / tau)).epsilon(1e-10).margin(1e-16));
      if (std::abs(err) > 1e-6 * target)  // beyond that, round-off in err dominates
        CHECK(err / prev_err == Approx(std::exp(-dt / tau)).epsilon(1e-8));
    }
  }
  CHECK(w.lambda_0() == Approx(target).epsilon(1e-8));  // 10 revolutions = 20 tau
  CHECK(w.lambda_target() == Approx(target).epsilon(1e-14));
  // kx follows the current lambda.
  const skew_state st = skew_state::from(mu, lfs + w.lambda_0());
  CHECK(w.kx() == Approx(15 * pi / 32 * std::tan(st.chi / 2)).epsilon(1e-12));

  SECTION("the lag is independent of how the time is split") {
    frozen_run<pitt_peters> a(p), b(p);
    a.initialize(s);
    b.initialize(s);
    a.advance(0.3 * tau, s, s);
    for (int i = 0; i < 3; ++i) b.advance(0.1 * tau, s, s);
    CHECK(a.lambda_0() == Approx(b.lambda_0()).epsilon(1e-13));
  }
  SECTION("relaxation_revs = 0 follows the thrust at once; not coupled holds the fixed value") {
    frozen_params q = p;
    q.relaxation_revs = 0;
    frozen_run<pitt_peters> a(q);
    a.initialize(s);
    a.advance(dt, s, s);
    CHECK(a.lambda_0() == Approx(target).epsilon(1e-14));
    q.thrust_coupled = false;
    q.fixed_lambda_i = 0.04;
    frozen_run<pitt_peters> b(q);
    b.initialize(s);
    b.advance(dt, s, s);
    CHECK(b.lambda_0() == 0.04);
    CHECK(b.ct() == Approx(ct).epsilon(1e-14));
  }
}

TEST_CASE("Prandtl tip and root loss", "[inflow][loss]") {
  const int nb = 4;
  const double lambda = 0.05, floor = 0.1;
  CHECK(prandtl_tip_factor(nb, 1.0, lambda, floor) == floor);
  CHECK(prandtl_tip_factor(nb, 1.3, lambda, floor) == floor);
  CHECK(prandtl_tip_factor(nb, 0.5, lambda, floor) == Approx(1.0).epsilon(1e-8));
  CHECK(prandtl_tip_factor(nb, 0.0, lambda, floor) == Approx(1.0).epsilon(1e-12));
  const double x = 0.98, f = nb * (1 - x) / (2 * lambda);
  CHECK(prandtl_tip_factor(nb, x, lambda, floor) ==
        Approx(2 / pi * std::acos(std::exp(-f))).epsilon(1e-14));
  CHECK(prandtl_root_factor(nb, 0.2, 0.2, lambda, floor) == floor);
  CHECK(prandtl_root_factor(nb, 0.9, 0.2, lambda, floor) == Approx(1.0).epsilon(1e-12));

  frozen_params p;
  p.tip_loss = true;
  frozen_run<uniform> w(p);
  const double ct = 0.006;
  const rotor_snapshot s = snapshot(ct, 0, 0, nb);
  w.initialize(s);
  const double l0 = std::sqrt(ct / 2);
  CHECK(w.loss_factor(1.0) == p.loss_floor);
  CHECK(w.inflow_ratio(1.0, 0.3) == Approx(l0 / p.loss_floor).epsilon(1e-12));
  CHECK(w.inflow_ratio(0.5, 0.3) == Approx(l0).epsilon(1e-8));
  const double fx = 2 / pi * std::acos(std::exp(-nb * (1 - 0.97) / (2 * l0)));
  CHECK(w.inflow_ratio(0.97, 0) == Approx(l0 / fx).epsilon(1e-12));
  const std::vector<vec3> pts = {vec3(0.97 * radius, 0, 0)};
  std::vector<vec3> out(1);
  w.induced_velocity(s, pts, out);
  CHECK(out[0].z() == Approx(-l0 / fx * omega * radius).epsilon(1e-12));
}

TEST_CASE("frozen rejects invalid parameters and snapshots", "[inflow][errors]") {
  const auto member = [](auto&& make) -> std::string {
    try {
      make();
    } catch (const parameter_error& e) {
      return e.parameter();
    }
    return "";
  };
  frozen_params p;
  p.relaxation_revs = -1;
  CHECK(member([&] { frozen<drees>{p}; }) == "frozen_params.relaxation_revs");
  p = {};
  p.loss_floor = 0;
  CHECK(member([&] { frozen<drees>{p}; }) == "frozen_params.loss_floor");
  p = {};
  p.root_cutout = 1.0;
  CHECK(member([&] { frozen<drees>{p}; }) == "frozen_params.root_cutout");
  p = {};
  p.fixed_lambda_i = NAN;
  CHECK(member([&] { frozen<drees>{p}; }) == "frozen_params.fixed_lambda_i");

  frozen_run<drees> w;
  rotor_snapshot s = snapshot(0.006, 0.1);
  s.omega = 0;  // a rotor at rest (start of a spin-up) is allowed and has no inflow
  w.initialize(s);
  {
    std::vector<vec3> p0(2, vec3(0.5, 0.5, 0)), o0(2, vec3(1, 1, 1));
    w.induced_velocity(s, p0, o0);
    CHECK(o0[0].norm() == 0.0);
    CHECK(w.lambda_0() == 0.0);
  }
  s.omega = -1;
  CHECK(member([&] { w.initialize(s); }) == "rotor_snapshot.omega");
  s = snapshot(0.006, 0.1);
  s.radius = -1;
  CHECK(member([&] { w.initialize(s); }) == "rotor_snapshot.radius");
  s = snapshot(0.006, 0.1);
  w.initialize(s);
  CHECK(member([&] { w.advance(-1e-3, s, s); }) == "frozen.advance.dt");
  std::vector<vec3> pts(3), out(2);
  CHECK(member([&] { w.induced_velocity(s, pts, out); }) == "frozen.induced_velocity.out");
  s.omega = -5;
  out.resize(3);
  CHECK(member([&] { w.induced_velocity(s, pts, out); }) == "rotor_snapshot.omega");

  frozen_params q;
  q.tip_loss = true;
  frozen_run<uniform> t(q);
  rotor_snapshot z = snapshot(0.006, 0, 0, 0);
  CHECK(member([&] { t.initialize(z); }) == "rotor_snapshot.number_of_blades");
}

TEST_CASE("zero density (start-up ramp) gives CT = 0 and no inflow", "[inflow][frozen]") {
  rotor_snapshot s = snapshot(0.006, 0.1);
  s.density = 0;
  s.thrust = 0;
  frozen_run<drees> w;
  w.initialize(s);
  CHECK(w.ct() == 0.0);
  CHECK(w.lambda_0() == 0.0);
  CHECK(std::isfinite(w.kx()));
}

TEST_CASE("start-up search: converges where the plain substitution diverges", "[inflow][start]") {
  // A balance lambda = G(lambda) whose substitution diverges: G'(root) = -2.5 (high solidity), and
  // a curved one (G = sqrt(CT(lambda)/2) with CT linear in lambda, hover blade-element theory).
  const double root = 0.05;
  auto linear = [&](double x) { return root - 2.5 * (x - root); };
  const double k1 = 0.012, k2 = 0.2;  // CT = k1 - k2 lambda
  auto hover = [&](double x) { return std::sqrt(std::max(k1 - k2 * x, 0.0) / 2); };
  const double hover_root = (-k2 / 2 + std::sqrt(k2 * k2 / 4 + 2 * k1)) / 2;  // x^2 = (k1-k2 x)/2
  auto run = [](auto g, int n, bool search) {
    wake::detail::start_search s;
    double x = 0;
    for (int i = 0; i < n; ++i) x = search ? s.next(x, g(x) - x) : g(x);
    return x;
  };
  CHECK(std::abs(run(linear, 8, false) - root) > 1.0);  // substitution: |error| x 2.5 a pass
  CHECK(run(linear, 8, true) == Approx(root).epsilon(1e-10));
  CHECK(run(hover, 8, true) == Approx(hover_root).epsilon(1e-10));
}
