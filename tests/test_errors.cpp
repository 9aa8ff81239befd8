// Error reporting: parameter names in one style (docs/conventions.md, "Names in errors"), and
// messages built only when a check fails (counted with a replaced global operator new).
#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <functional>
#include <new>
#include <string>
#include <vector>

#include "azimuth/airfoil/airfoil.hpp"
#include "azimuth/analysis/revolution.hpp"
#include "azimuth/control/trim.hpp"
#include "azimuth/detail/config.hpp"
#include "azimuth/integrate/odeint.hpp"
#include "azimuth/solver/rotor_solver.hpp"
#include "azimuth/wake/frozen.hpp"
#include "azimuth/wake/vortex_particles/dynamics.hpp"
#include "azimuth_examples/harris_rotor.hpp"

// GCC pairs the inlined replacement delete (free) with the builtin notion of operator new and
// warns; both are replaced here, consistently, on malloc/free.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

// Every allocation of this executable goes through here, so a test can count the allocations of
// a piece of code (the messages of passing checks would be strings: at least one allocation each
// beyond the small-string buffer, and an ostringstream per formatted number). Not under
// AddressSanitizer, whose own operator new serves some allocations that the replaced delete
// would then free (alloc-dealloc-mismatch): there the counts are not taken and the count checks
// are skipped (they run in the Release build of the same test).
#if AZIMUTH_ASAN
#define AZIMUTH_TEST_COUNTS_ALLOCATIONS 0
#else
#define AZIMUTH_TEST_COUNTS_ALLOCATIONS 1
#endif
namespace {
std::atomic<long> allocations{0};
constexpr bool counting = AZIMUTH_TEST_COUNTS_ALLOCATIONS != 0;
}  // namespace
#if AZIMUTH_TEST_COUNTS_ALLOCATIONS
void* operator new(std::size_t n) {
  ++allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
#endif

using namespace azimuth;

namespace {

long allocations_of(const std::function<void()>& f) {
  const long before = allocations.load();
  f();
  return allocations.load() - before;
}

// owner.name[.name...]: identifiers [a-z][a-z0-9_]* joined by single dots, at least two.
bool dotted_path(const std::string& s) {
  std::size_t parts = 0, i = 0;
  while (i <= s.size()) {
    const std::size_t j = std::min(s.find('.', i), s.size());
    if (j == i || !(s[i] >= 'a' && s[i] <= 'z')) return false;
    for (std::size_t k = i; k < j; ++k)
      if (!((s[k] >= 'a' && s[k] <= 'z') || (s[k] >= '0' && s[k] <= '9') || s[k] == '_'))
        return false;
    ++parts;
    i = j + 1;
  }
  return parts >= 2;
}

std::string parameter_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const parameter_error& e) {
    return e.parameter();
  }
  return "(no parameter_error)";
}

}  // namespace

TEST_CASE("require joins the message parts only when the check fails", "[errors]") {
  int calls = 0;
  auto describe = [&] {
    ++calls;
    return std::string("described");
  };
  CHECK_NOTHROW(require(true, "t.x", "must be > 0, got ", 0.5, describe));
  CHECK(calls == 0);
  if (counting)
    CHECK(allocations_of([] { require(true, "t.x", "got ", 0.123456789, " at ", 42, "th"); }) == 0);
  try {
    require(false, "t.x", "must be > 0, got ", 0.5, ", entry ", 3, ", ", describe);
    FAIL("no exception");
  } catch (const parameter_error& e) {
    CHECK(e.parameter() == "t.x");
    CHECK(std::string(e.what()) ==
          "invalid parameter 't.x': must be > 0, got 0.5, entry 3, described");
  }
  CHECK(calls == 1);
}

TEST_CASE("building a model formats no message for the checks that pass", "[errors]") {
  // rigid_hinged checks m(r) >= 0 at each of its 2001 Simpson nodes and a table checks each of
  // its values: a message built per check was thousands of allocations per construction.
  if (!counting) {
    WARN("allocation counts are not taken under AddressSanitizer (see the top of this file)");
    return;
  }
  const auto params = harris::blade_params();
  const long blade = allocations_of([&] { blade::rigid_hinged b(params); });
  INFO("rigid_hinged construction: " << blade << " allocations");
  CHECK(blade < 100);
  const auto data = airfoil::read_cld(AZIMUTH_DATA_DIR "/23573.cld");
  const long table = allocations_of([&] { airfoil::table t(data); });
  INFO("table construction (" << 3 * data.cl.values.size() << " values): " << table
                              << " allocations");
  CHECK(table < 100);
  // the accumulator checks its input at every sample of every blade
  analysis::revolution_accumulator acc(36, 4, blade::rigid_hinged::observables);
  const std::array<double, 2> v{0.01, 0.0};
  CHECK(allocations_of([&] {
          for (int i = 0; i < 1000; ++i) acc.add_blade(0, 0.1 * i, v);
        }) == 0);
}

TEST_CASE("parameter names follow one style: type.member, function.argument", "[errors]") {
  struct probe {
    std::string expected;
    std::function<void()> trigger;
  };
  const std::vector<probe> probes = {
      {"controls.omega", [] { controls{}.validate(); }},
      {"flight_condition.density",
       [] {
         flight_condition f;
         f.density = -1;
         f.validate();
       }},
      {"solver_settings.steps_per_revolution",
       [] {
         solver_settings s;
         s.steps_per_revolution = 2;
         s.validate();
       }},
      {"frozen_params.loss_floor",
       [] {
         wake::frozen_params p;
         p.loss_floor = 2;
         p.validate();
       }},
      {"momentum_inflow.mu", [] { (void)wake::momentum_inflow(0.01, -1, 0); }},
      {"thin_airfoil.lift_slope",
       [] {
         airfoil::thin_airfoil t;
         t.lift_slope = 0;
         t.validate();
       }},
      {"viterna_cd_max.aspect_ratio", [] { (void)airfoil::viterna_cd_max(-1); }},
      {"table.cd_max",
       [] {
         airfoil::table t(
             airfoil::make_table_data("x", {-0.1, 0.1}, {0.0}, {0, 1}, {0, 0}, {0, 0}));
         t.cd_max = 0;
         t.validate();
       }},
      {"table_data.cd.values",
       [] {
         (void)airfoil::make_table_data("x", {-0.1, 0.1}, {0.0}, {0, 1}, {0, NAN}, {0, 0});
       }},
      {"planform.radius",
       [] {
         geometry::planform p;
         p.radius = 0;
         p.validate();
       }},
      {"rigid_hinged_params.flap.spring",
       [] {
         auto p = harris::blade_params();
         p.flap.spring = -1;
         blade::rigid_hinged b(p);
       }},
      {"dopri5.abs_tol",
       [] {
         std::array<double, 1> x{0};
         integrate::dopri5{-1, 1}.do_step([](const auto&, auto& d, double) { d[0] = 0; }, x, 0,
                                          0.1);
       }},
      {"revolution_accumulator.steps_per_revolution",
       [] { analysis::revolution_accumulator a(2, 1, blade::rigid_hinged::observables); }},
      {"field_dynamics_params.viscosity",
       [] {
         vpm::field_dynamics_params p;
         p.viscosity = -1;
         p.validate();
       }},
      {"particle_field.add.sigma",
       [] {
         vpm::particle_field<double> f;
         f.add(vec3::Zero(), vec3::UnitZ(), -1.0);
       }},
  };
  // the style check itself: the three old styles' bare names fail it
  CHECK(!dotted_path("viscosity"));
  CHECK(!dotted_path("lift_slope"));
  CHECK(!dotted_path("a..b"));
  CHECK(!dotted_path("Controls.omega"));
  CHECK(dotted_path("table_data.cl.alpha"));
  for (const auto& p : probes) {
    const std::string name = parameter_of(p.trigger);
    INFO("expected " << p.expected << ", got " << name);
    CHECK(dotted_path(name));
    CHECK(name == p.expected);
  }
}
