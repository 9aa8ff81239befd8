// The rotor case reader's definitions (io/rotor_case_reader.hpp): included by it, or compiled
// once in azimuth::compiled (src/case/reader.cpp, AZIMUTH_CASE_READER_SEPARATE_COMPILATION).
#pragma once

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "azimuth/airfoil/c81.hpp"
#include "azimuth/airfoil/cld.hpp"
#include "azimuth/airfoil/radial.hpp"
#include "azimuth/case/rotor_case.hpp"
#include "azimuth/io/toml_errors.hpp"
#include "azimuth/wake/vortex_particles/dynamics.hpp"

#include "azimuth/io/rotor_case_reader.hpp"

namespace azimuth::io {

namespace detail {

// The reason of a parameter_error without its "invalid parameter 'name': " prefix.
inline std::string reason(const parameter_error& e) {
  const std::string w = e.what(), prefix = "invalid parameter '" + e.parameter() + "': ";
  return w.rfind(prefix, 0) == 0 ? w.substr(prefix.size()) : w;
}

// A key of a table of the case (what an error from a library validation is reported against).
struct case_key {
  toml_table_reader* table;
  std::string key;
};

// Runs f; a parameter_error naming a library parameter found in `keys` is reported against that
// key of the case (file, line, key), any other against `fallback`.
template <class F>
void validate_as(const std::map<std::string, case_key>& keys, const case_key& fallback, F&& f) {
  try {
    f();
  } catch (const parameter_error& e) {
    const auto it = keys.find(e.parameter());
    const case_key& k = it != keys.end() ? it->second : fallback;
    k.table->fail(k.key, reason(e));
  }
}

// A number, or an array of [r, value] pairs (r [m] strictly increasing), times `scale`.
inline geometry::radial_function read_radial(toml_table_reader& t, const std::string& key,
                                             double scale, std::optional<double> fallback) {
  const toml::node* n = t.get(key);
  if (!n) {
    if (!fallback) t.require(key);
    return geometry::radial_function::constant(*fallback * scale);
  }
  if (n->is_integer() || n->is_floating_point())
    return geometry::radial_function::constant(t.number_of(*n, key) * scale);
  const toml::array* a = n->as_array();
  if (!a || a->empty())
    t.fail(key, "expected a number or a non-empty array of [r, value] pairs, found " +
                    std::string(a ? "an empty array" : toml_type_name(*n)));
  geometry::radial_function f;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::node& e = *a->get(i);
    const std::string at = key + "[" + std::to_string(i) + "]";
    const toml::array* pair = e.as_array();
    if (!pair || pair->size() != 2)
      t.fail_at(e, at,
                "expected a pair [r, value], found " + std::string(toml_type_name(e)) +
                    (pair ? " of " + std::to_string(pair->size()) + " elements" : ""));
    const double r = t.number_of(*pair->get(0), at), v = t.number_of(*pair->get(1), at);
    if (i > 0 && !(r > f.r.back()))
      t.fail_at(e, at,
                "radii must be strictly increasing, got r = " + azimuth::detail::fmt(r) +
                    " m after " + azimuth::detail::fmt(f.r.back()) + " m");
    f.r.push_back(r);
    f.values.push_back(v * scale);
  }
  return f;
}

inline std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// The airfoils of [rotor]: "thin", a .cld/.c81 file, or [[r_from, "thin" | "file"], ...].
class airfoil_reader {
 public:
  airfoil_reader(toml_table_reader& t, std::vector<std::filesystem::path> dirs)
      : t_(t), dirs_(std::move(dirs)) {}

  airfoil::radial_distribution<> read(double root_cutout) {
    const toml::node& n = t_.require("airfoil");
    struct section {
      double r_from;
      std::string name;
      const toml::node* at;
      std::string what;
    };
    std::vector<section> sections;
    if (n.is_string()) {
      sections.push_back({0.0, t_.string_of(n, "airfoil"), &n, "airfoil"});
    } else if (const toml::array* a = n.as_array(); a && !a->empty()) {
      for (std::size_t i = 0; i < a->size(); ++i) {
        const toml::node& e = *a->get(i);
        const std::string at = "airfoil[" + std::to_string(i) + "]";
        const toml::array* pair = e.as_array();
        if (!pair || pair->size() != 2)
          t_.fail_at(e, at,
                     "expected a pair [r_from, \"thin\" or \"file\"], found " +
                         std::string(toml_type_name(e)));
        const double r = t_.number_of(*pair->get(0), at);
        if (!sections.empty() && !(r > sections.back().r_from))
          t_.fail_at(e, at,
                     "section starts must be strictly increasing, got r_from = " +
                         azimuth::detail::fmt(r) + " m after " +
                         azimuth::detail::fmt(sections.back().r_from) + " m");
        if (sections.empty() && r > root_cutout)
          t_.fail_at(e, at,
                     "the first section must start at or inboard of the root cut-out (" +
                         azimuth::detail::fmt(root_cutout) + " m), got " + azimuth::detail::fmt(r) +
                         " m");
        sections.push_back({r, t_.string_of(*pair->get(1), at), pair->get(1), at});
      }
    } else {
      t_.fail("airfoil",
              "expected \"thin\", a .cld or .c81 file name, or an array of "
              "[r_from, name] pairs, found " +
                  std::string(n.as_array() ? "an empty array" : toml_type_name(n)));
    }
    // the files first (a missing file is the mistake to report), then the thin airfoil's keys
    std::vector<std::optional<airfoil::table>> tables;
    for (const auto& s : sections)
      tables.push_back(s.name == "thin"
                           ? std::nullopt
                           : std::optional<airfoil::table>(load(s.name, *s.at, s.what)));
    const bool any_thin = std::any_of(sections.begin(), sections.end(),
                                      [](const section& s) { return s.name == "thin"; });
    airfoil::thin_airfoil thin;
    for (const char* key : {"lift_slope", "cd0", "cd2"}) {
      if (t_.has(key) && !any_thin)
        notes_.push_back(t_.where(key) +
                         "applies to \"thin\" airfoils only and rotor.airfoil "
                         "names none: ignored");
    }
    thin.lift_slope = t_.checked("lift_slope", t_.number_or("lift_slope", 2 * pi), true);
    thin.cd0 = t_.checked("cd0", t_.number_or("cd0", 0.0), false);
    thin.cd2 = t_.checked("cd2", t_.number_or("cd2", 0.0), false);
    airfoil::radial_distribution<> out;
    for (std::size_t i = 0; i < sections.size(); ++i) {
      if (tables[i])
        out.add(sections[i].r_from, airfoil::any_airfoil(*tables[i]));
      else
        out.add(sections[i].r_from, airfoil::any_airfoil(thin));
    }
    return out;
  }

 private:
  airfoil::table load(const std::string& name, const toml::node& at, const std::string& what) {
    const std::filesystem::path p(name);
    std::vector<std::filesystem::path> tried;
    std::filesystem::path found;
    if (p.is_absolute()) {
      tried.push_back(p);
    } else {
      for (const auto& d : dirs_) tried.push_back(d / p);
    }
    for (const auto& c : tried)
      if (std::filesystem::is_regular_file(c)) {
        found = c;
        break;
      }
    if (found.empty()) {
      std::string where;
      for (const auto& c : tried) where += (where.empty() ? "" : ", ") + c.string();
      t_.fail_at(at, what, "airfoil file '" + name + "' not found (looked for " + where + ")");
    }
    const std::string key = std::filesystem::weakly_canonical(found).string();
    if (const auto it = cache_.find(key); it != cache_.end()) return it->second;
    const std::string ext = lower(found.extension().string());
    if (ext != ".cld" && ext != ".c81")
      t_.fail_at(at, what,
                 "unknown airfoil file type '" + found.extension().string() + "' of '" + name +
                     "': expected .cld, .c81 or \"thin\"");
    try {
      airfoil::table tab(ext == ".cld" ? airfoil::read_cld(found) : airfoil::read_c81(found));
      cache_.emplace(key, tab);
      return tab;
    } catch (const error& e) {
      t_.fail_at(at, what, "cannot read airfoil file '" + found.string() + "': " + e.what());
    }
  }

  toml_table_reader& t_;
  std::vector<std::filesystem::path> dirs_;
  std::map<std::string, airfoil::table> cache_;
  std::vector<std::string> notes_;

 public:
  /// Keys that were read but do not apply (file:line: key: why).
  const std::vector<std::string>& notes() const noexcept { return notes_; }
};

// An array of three numbers, or of [r, v1, v2, v3] rows (r [m] strictly increasing): three
// radial functions (the section inertia of a beam blade).
inline std::array<geometry::radial_function, 3> read_radial3(
    toml_table_reader& t, const std::string& key, const std::array<double, 3>& fallback) {
  std::array<geometry::radial_function, 3> out{fallback[0], fallback[1], fallback[2]};
  const toml::node* n = t.get(key);
  if (!n) return out;
  const toml::array* a = n->as_array();
  if (!a || a->empty())
    t.fail(key, "expected [i1, i2, i3] or an array of [r, i1, i2, i3] rows, found " +
                    std::string(a ? "an empty array" : toml_type_name(*n)));
  if (!a->get(0)->is_array()) {
    if (a->size() != 3)
      t.fail(key, "expected three numbers [i1, i2, i3], found " + std::to_string(a->size()));
    for (std::size_t i = 0; i < 3; ++i)
      out[i] = t.number_of(*a->get(i), key + "[" + std::to_string(i) + "]");
    return out;
  }
  for (auto& f : out) f = geometry::radial_function{};
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::node& e = *a->get(i);
    const std::string at = key + "[" + std::to_string(i) + "]";
    const toml::array* row = e.as_array();
    if (!row || row->size() != 4)
      t.fail_at(e, at, "expected a row [r, i1, i2, i3], found " + std::string(toml_type_name(e)));
    const double r = t.number_of(*row->get(0), at);
    if (i > 0 && !(r > out[0].r.back()))
      t.fail_at(e, at,
                "radii must be strictly increasing, got r = " + azimuth::detail::fmt(r) +
                    " m after " + azimuth::detail::fmt(out[0].r.back()) + " m");
    for (std::size_t k = 0; k < 3; ++k) {
      out[k].r.push_back(r);
      out[k].values.push_back(t.number_of(*row->get(k + 1), at));
    }
  }
  return out;
}

// A value as text: numbers in their shortest exact form (0.0582, not 0.058200000000000002),
// strings quoted, arrays element by element.
inline std::string value_text(const toml::node& v) {
  if (const toml::array* a = v.as_array()) {
    std::string s = "[";
    for (std::size_t i = 0; i < a->size(); ++i) s += (i ? ", " : "") + value_text(*a->get(i));
    return s + "]";
  }
  if (v.is_floating_point()) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, *v.value<double>());
    return std::string(buf, r.ptr);
  }
  if (v.is_integer()) return std::to_string(*v.value<std::int64_t>());
  if (v.is_string()) return "\"" + *v.value<std::string>() + "\"";
  std::ostringstream os;
  v.visit([&](const auto& x) { os << x; });
  return os.str();
}

// Every key of the document (dotted) with its value as TOML text, depth first in file order.
inline void flatten(const toml::table& t, const std::string& prefix,
                    std::vector<std::pair<std::string, std::string>>& out) {
  for (auto&& [k, v] : t) {
    const std::string key =
        prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const toml::table* sub = v.as_table()) {
      flatten(*sub, key, out);
      continue;
    }
    out.emplace_back(key, value_text(v));
  }
}

// The keys that define the model (what a restart file must match): everything but the title,
// the controls (a restart's controls replace them), the trim and the periodicity settings.
inline std::vector<std::pair<std::string, std::string>> model_keys(const toml::table& root) {
  std::vector<std::pair<std::string, std::string>> all, out;
  flatten(root, "", all);
  for (auto& kv : all) {
    const std::string& k = kv.first;
    const bool run_control =
        k == "title" || k.rfind("controls.", 0) == 0 || k.rfind("trim.", 0) == 0 ||
        k == "numerics.max_revolutions" || k == "numerics.min_revolutions" ||
        k == "numerics.harmonic_tolerance_deg" || k == "numerics.load_tolerance" ||
        k == "numerics.averaging_revolutions";
    if (!run_control) out.push_back(std::move(kv));
  }
  return out;
}

inline std::vector<std::string> names_of_wakes() {
  std::vector<std::string> v;
  for (const auto& w : wake_kinds) v.emplace_back(w.name);
  return v;
}
inline std::vector<std::string> names_of_targets() {
  std::vector<std::string> v;
  for (const auto& [k, n] : trim_target_names) v.emplace_back(n);
  return v;
}

}  // namespace detail

AZIMUTH_CASE_READER_DECL rotor_case read_rotor_case(const std::filesystem::path& file,
                                                    const rotor_case_options& opt) {
  using detail::case_key;
  const std::string path = file.string();
  if (!std::filesystem::is_regular_file(file))
    throw file_error(path, 0, "the case file does not exist or is not a regular file");
  toml_document doc = toml_document::parse_file(path);
  for (const auto& o : opt.overrides) doc.set(o);

  rotor_case c;
  c.source = path;
  toml_table_reader root(doc, &doc.root(), "");
  root.expect({"title", "rotor", "blade", "hub", "mass", "operating", "controls", "trim", "wake",
               "numerics"});
  c.title = root.string_or("title", file.stem().string());

  // [blade]: the model first (what [hub] and [mass] mean depends on it)
  toml_table_reader bl(doc, root.table("blade", false), "blade");
  const bool beam = bl.choice_or("model", "rigid", {"rigid", "beam"}) == "beam";
  if (beam) {
    bl.expect({"model", "elements", "root", "stiffness_scale", "section"});
    c.blade.params = blade::elastic_blade_params{};
  } else {
    bl.expect({"model"});
  }

  // [rotor]
  toml_table_reader rotor(doc, root.table("rotor", true), "rotor");
  rotor.expect({"blades", "radius", "root_cutout", "chord", "twist_deg", "stations", "spacing",
                "airfoil", "lift_slope", "cd0", "cd2"});
  c.blades = static_cast<int>(rotor.integer("blades", 1, 64));
  auto& pf = c.blade.planform();
  pf.radius = rotor.checked("radius", rotor.number("radius"), true);
  pf.root_cutout = rotor.checked("root_cutout", rotor.number_or("root_cutout", 0.0), false);
  pf.chord = detail::read_radial(rotor, "chord", 1.0, std::nullopt);
  pf.twist = detail::read_radial(rotor, "twist_deg", deg_to_rad(1.0), 0.0);
  pf.stations = static_cast<int>(rotor.integer_or("stations", 24, 1, 10000));
  pf.spacing = rotor.choice_or("spacing", "uniform", {"uniform", "cosine"}) == "cosine"
                   ? geometry::station_spacing::cosine
                   : geometry::station_spacing::uniform;
  std::vector<std::filesystem::path> dirs{file.parent_path().empty() ? std::filesystem::path(".")
                                                                     : file.parent_path()};
  dirs.insert(dirs.end(), opt.data_dirs.begin(), opt.data_dirs.end());
  detail::airfoil_reader foils(rotor, dirs);
  c.airfoil = foils.read(pf.root_cutout);
  c.notes.insert(c.notes.end(), foils.notes().begin(), foils.notes().end());

  // [hub]: offsets, springs, dampers, locks and precone act at the hinges of either blade
  toml_table_reader hub(doc, root.table("hub", true), "hub");
  hub.expect({"flap_hinge_offset", "lag_hinge_offset", "flap", "lag", "flap_spring", "lag_spring",
              "flap_damper", "lag_damper", "precone_deg"});
  const double e_flap =
      hub.checked("flap_hinge_offset", hub.number_or("flap_hinge_offset", 0.0), false);
  const double e_lag =
      hub.checked("lag_hinge_offset", hub.number_or("lag_hinge_offset", e_flap), false);
  blade::hinge flap, lag;
  flap.locked = hub.choice_or("flap", "free", {"free", "locked"}) == "locked";
  lag.locked = hub.choice_or("lag", "free", {"free", "locked"}) == "locked";
  flap.spring = hub.checked("flap_spring", hub.number_or("flap_spring", 0.0), false);
  lag.spring = hub.checked("lag_spring", hub.number_or("lag_spring", 0.0), false);
  flap.damper = hub.checked("flap_damper", hub.number_or("flap_damper", 0.0), false);
  lag.damper = hub.checked("lag_damper", hub.number_or("lag_damper", 0.0), false);
  const double precone_deg = hub.number_or("precone_deg", 0.0);
  if (!(std::abs(precone_deg) < 90)) hub.fail("precone_deg", "must be within +-90 deg");
  flap.preset = deg_to_rad(precone_deg);

  toml_table_reader mass(doc, root.table("mass", false), "mass");
  toml_table_reader section(doc, beam ? bl.table("section", true) : nullptr, "blade.section");
  if (auto* r = c.blade.rigid()) {
    r->hub.flap_hinge_offset = e_flap;
    r->hub.lag_hinge_offset = e_lag;
    r->flap = flap;
    r->lag = lag;
    // [mass] (optional when both hinges are locked: a locked blade's mass does not enter)
    const bool locked = flap.locked && lag.locked;
    if (!mass.present() && !locked) root.table("mass", true);
    if (mass.present()) {
      mass.expect({"mass_per_length", "mass_start", "flap_first_moment", "flap_inertia"});
      r->mass_per_length = detail::read_radial(mass, "mass_per_length", 1.0, std::nullopt);
      r->mass_start = mass.checked("mass_start", mass.number_or("mass_start", 0.0), false);
      if (auto s = mass.optional_number("flap_first_moment"))
        r->flap_first_moment = mass.checked("flap_first_moment", *s, true);
      if (auto i = mass.optional_number("flap_inertia"))
        r->flap_inertia = mass.checked("flap_inertia", *i, true);
    }
  } else {
    auto& b = *c.blade.beam();
    if (mass.present())
      mass.fail("mass_per_length",
                "a beam blade's mass is blade.section.mass_per_length "
                "(the [mass] table is the rigid blade's)");
    if (e_lag != e_flap)
      hub.fail("lag_hinge_offset",
               "a beam blade's flap and lag hinges coincide: give "
               "lag_hinge_offset = flap_hinge_offset (or leave it out)");
    b.root_offset = e_flap;
    b.flap = flap;
    b.lag = lag;
    b.root = bl.choice_or("root", "hinged", {"hinged", "clamped"}) == "clamped"
                 ? blade::blade_root::clamped
                 : blade::blade_root::hinged;
    b.elements = static_cast<int>(bl.integer_or("elements", 16, 2, 10000));
    b.stiffness_scale = bl.checked("stiffness_scale", bl.number_or("stiffness_scale", 1.0), true);
    section.expect({"EA", "GA2", "GA3", "GJ", "EI2", "EI3", "mass_per_length", "inertia"});
    auto& sc = b.section;
    sc.ea = detail::read_radial(section, "EA", 1.0, std::nullopt);
    sc.ga2 = detail::read_radial(section, "GA2", 1.0, std::nullopt);
    sc.ga3 = detail::read_radial(section, "GA3", 1.0, std::nullopt);
    sc.gj = detail::read_radial(section, "GJ", 1.0, std::nullopt);
    sc.ei2 = detail::read_radial(section, "EI2", 1.0, std::nullopt);
    sc.ei3 = detail::read_radial(section, "EI3", 1.0, std::nullopt);
    sc.mass_per_length = detail::read_radial(section, "mass_per_length", 1.0, std::nullopt);
    if (!section.has("inertia")) section.require("inertia");
    sc.inertia = detail::read_radial3(section, "inertia", {0, 0, 0});
  }

  // [operating]
  toml_table_reader op(doc, root.table("operating", true), "operating");
  op.expect({"omega", "rpm", "density", "speed_of_sound", "advance_ratio", "speed",
             "shaft_tilt_deg", "gravity", "density_ramp_revs"});
  const auto omega = op.optional_number("omega"), rpm = op.optional_number("rpm");
  if (omega && rpm)  // name the one an override added, if any
    op.fail(doc.override_of("operating.omega") ? "omega" : "rpm",
            "give omega or rpm, not both (remove the other from the command line: --set "
            "operating.rpm= or --set operating.omega=)");
  if (!omega && !rpm) op.fail("omega", "missing (required; or give rpm)");
  c.control.omega =
      omega ? op.checked("omega", *omega, true) : op.checked("rpm", *rpm, true) * 2 * pi / 60;
  if (auto* b = c.blade.beam()) b->omega = c.control.omega;
  auto& f = c.flight;
  f.density = op.checked("density", op.number_or("density", 1.225), true);
  f.speed_of_sound = op.checked("speed_of_sound", op.number_or("speed_of_sound", 340.3), true);
  const double tilt_deg = op.number_or("shaft_tilt_deg", 0.0);
  if (!(std::abs(tilt_deg) < 90)) op.fail("shaft_tilt_deg", "must be within +-90 deg");
  f.shaft_tilt = deg_to_rad(tilt_deg);
  f.gravity = op.checked("gravity", op.number_or("gravity", standard_gravity), false);
  const bool gravity = f.gravity > 0;
  std::visit([&](auto& p) { p.gravity = gravity; }, c.blade.params);
  const auto mu = op.optional_number("advance_ratio"), speed = op.optional_number("speed");
  if (mu && speed)
    op.fail(doc.override_of("operating.advance_ratio") ? "advance_ratio" : "speed",
            "give advance_ratio or speed, not both (--set operating.speed= removes speed)");
  if (mu)
    f.speed = op.checked("advance_ratio", *mu, false) * c.control.omega * pf.radius /
              std::cos(f.shaft_tilt);
  if (speed) f.speed = op.checked("speed", *speed, false);
  f.density_ramp_time =
      op.checked("density_ramp_revs", op.number_or("density_ramp_revs", 0.0), false) * 2 * pi /
      c.control.omega;

  // [controls]
  toml_table_reader ctl(doc, root.table("controls", true), "controls");
  ctl.expect({"collective_deg", "cyclic_cos_deg", "cyclic_sin_deg", "collective_reference"});
  auto angle = [](toml_table_reader& t, const char* key, std::optional<double> fallback) {
    const double v = fallback ? t.number_or(key, *fallback) : t.number(key);
    if (!(std::abs(v) <= 90))
      t.fail(key, "must be within +-90 deg, got " + azimuth::detail::fmt(v));
    return deg_to_rad(v);
  };
  c.control.collective = angle(ctl, "collective_deg", std::nullopt);
  c.control.a1_cyclic = angle(ctl, "cyclic_cos_deg", 0.0);
  c.control.b1_cyclic = angle(ctl, "cyclic_sin_deg", 0.0);
  const std::string ref =
      ctl.choice_or("collective_reference", "r75", {"r75", "root", "zero_twist"});
  c.control.reference = ref == "root"         ? collective_reference::root
                        : ref == "zero_twist" ? collective_reference::zero_twist
                                              : collective_reference::r75;

  // [trim]
  toml_table_reader trim(doc, root.table("trim", false), "trim");
  trim.expect({"target", "method", "ct_over_sigma", "ct", "a1_deg", "b1_deg", "hub_mx", "hub_my",
               "max_iterations", "ct_tolerance", "flapping_tolerance_deg", "moment_tolerance",
               "perturbation_deg", "max_step_deg", "stall_ratio", "lift_slope"});
  auto& t = c.trim;
  t.target = *parse_trim_target(trim.choice_or("target", "none", detail::names_of_targets()));
  c.method = trim.choice_or("method", "newton", {"newton", "march"}) == "march"
                 ? trim_method::march
                 : trim_method::newton;
  if (c.method == trim_method::march && t.target != trim_target::none &&
      t.target != trim_target::thrust)
    trim.fail("method", "'march' trims the thrust only (target \"thrust\"), not '" +
                            std::string(to_string(t.target)) + "'");
  t.ct_over_sigma = trim.optional_number("ct_over_sigma");
  t.ct = trim.optional_number("ct");
  if (t.target != trim_target::none) {
    if (t.ct_over_sigma && t.ct)
      trim.fail(doc.override_of("trim.ct_over_sigma") ? "ct_over_sigma" : "ct",
                "give ct_over_sigma or ct, not both (--set trim.ct= removes ct)");
    if (!t.ct_over_sigma && !t.ct)
      trim.fail("ct_over_sigma", "missing: target '" + std::string(to_string(t.target)) +
                                     "' needs ct_over_sigma or ct");
  }
  t.a1 = deg_to_rad(trim.number_or("a1_deg", 0.0));
  t.b1 = deg_to_rad(trim.number_or("b1_deg", 0.0));
  t.hub_mx = trim.number_or("hub_mx", 0.0);
  t.hub_my = trim.number_or("hub_my", 0.0);
  t.max_iterations = static_cast<int>(trim.integer_or("max_iterations", 15, 0, 1000));
  t.ct_tolerance = trim.checked("ct_tolerance", trim.number_or("ct_tolerance", 2e-5), true);
  t.flapping_tolerance = deg_to_rad(trim.checked(
      "flapping_tolerance_deg", trim.number_or("flapping_tolerance_deg", 0.005), true));
  t.moment_tolerance =
      trim.checked("moment_tolerance", trim.number_or("moment_tolerance", 2e-5), true);
  t.perturbation =
      deg_to_rad(trim.checked("perturbation_deg", trim.number_or("perturbation_deg", 0.2), true));
  t.max_step = deg_to_rad(trim.checked("max_step_deg", trim.number_or("max_step_deg", 3.0), true));
  t.stall_ratio = trim.number_or("stall_ratio", 0.5);
  if (!(t.stall_ratio > 0 && t.stall_ratio < 1)) trim.fail("stall_ratio", "must be in (0, 1)");
  if (auto a = trim.optional_number("lift_slope"))
    c.lift_slope = trim.checked("lift_slope", *a, true);

  // [wake]: the model, then the keys of its kind
  toml_table_reader wk(doc, root.table("wake", false), "wake");
  c.wake.kind = *parse_wake_kind(wk.choice_or("model", "drees", detail::names_of_wakes()));
  std::vector<std::string> wake_keys{"model"};
  double inboard_revs = 0;
  if (info(c.wake.kind).frozen) {
    auto& w = c.wake.frozen;
    w.tip_loss = wk.boolean_or("tip_loss", false);
    w.root_loss = wk.boolean_or("root_loss", false);
    w.root_cutout = pf.root_cutout / pf.radius;
    w.relaxation_revs = wk.checked("relaxation_revs", wk.number_or("relaxation_revs", 0.5), false);
    w.loss_floor = wk.number_or("loss_floor", 0.1);
    if (!(w.loss_floor > 0 && w.loss_floor <= 1)) wk.fail("loss_floor", "must be in (0, 1]");
    wake_keys.insert(wake_keys.end(), {"tip_loss", "root_loss", "relaxation_revs", "loss_floor"});
  } else {  // vpm
    auto& w = c.wake.particles;
    w.overlap = wk.number_or("overlap", w.overlap);
    w.particles_per_step = static_cast<int>(wk.integer_or("particles_per_step", 2, 1, 64));
    w.filament_core =
        wk.checked("filament_core", wk.number_or("filament_core", w.filament_core), true);
    const double removal = wk.checked("removal_radii", wk.number_or("removal_radii", 3.0), false);
    if (removal > 0 && removal < wake::min_removal_radii)
      wk.fail("removal_radii", wake::removal_bound_reason(removal));
    w.removal_distance = removal * pf.radius;
    w.dynamics.relaxation = wk.number_or("relaxation", w.dynamics.relaxation);
    const std::string stretching =
        wk.choice_or("stretching", "none", {"none", "classic", "transposed"});
    w.dynamics.stretching = stretching == "classic"      ? vpm::stretching_scheme::classic
                            : stretching == "transposed" ? vpm::stretching_scheme::transposed
                                                         : vpm::stretching_scheme::none;
    const std::string scheme = wk.choice_or("integrator", "ab2", {"euler", "rk3", "ab2"});
    w.dynamics.integrator = scheme == "euler" ? vpm::time_scheme::euler
                            : scheme == "rk3" ? vpm::time_scheme::rk3
                                              : vpm::time_scheme::ab2;
    w.start_step = wk.integer_or("start_step", 0, 0, 100000000);
    const double cutoff =
        wk.checked("inboard_cutoff_radii", wk.number_or("inboard_cutoff_radii", 0.0), false);
    if (!(cutoff <= 1)) wk.fail("inboard_cutoff_radii", "must be in [0, 1] (a fraction of R)");
    w.inboard_cutoff_radius = cutoff * pf.radius;
    inboard_revs =
        wk.checked("inboard_cutoff_revs", wk.number_or("inboard_cutoff_revs", 0.0), false);
    c.wake.double_precision = wk.choice_or("precision", "float", {"float", "double"}) == "double";
    if (wk.choice_or("evaluator", "tree", {"tree", "direct"}) == "direct")
      c.wake.evaluator.crossover = vpm::tree_evaluator::never_tree;
    auto& cp = c.settings.coupling;
    cp.iterations = static_cast<int>(wk.integer_or("coupling_iterations", cp.iterations, 2, 10000));
    cp.tolerance =
        wk.checked("coupling_tolerance", wk.number_or("coupling_tolerance", cp.tolerance), true);
    cp.relaxation = wk.number_or("coupling_relaxation", cp.relaxation);
    wake_keys.insert(wake_keys.end(),
                     {"overlap", "particles_per_step", "filament_core", "removal_radii",
                      "relaxation", "stretching", "integrator", "start_step",
                      "inboard_cutoff_radii", "inboard_cutoff_revs", "precision", "evaluator",
                      "coupling_iterations", "coupling_tolerance", "coupling_relaxation"});
  }
  wk.expect(wake_keys);

  // [numerics]
  toml_table_reader num(doc, root.table("numerics", false), "numerics");
  num.expect({"steps_per_revolution", "max_revolutions", "min_revolutions",
              "harmonic_tolerance_deg", "load_tolerance", "averaging_revolutions",
              "small_angle_aerodynamics", "newton_tolerance", "rho_inf"});
  c.settings.steps_per_revolution =
      static_cast<int>(num.integer_or("steps_per_revolution", 72, 8, 100000));
  c.wake.particles.inboard_cutoff_steps =
      std::lround(inboard_revs * c.settings.steps_per_revolution);
  auto& p = t.periodic;
  p.max_revolutions = static_cast<int>(num.integer_or("max_revolutions", 80, 1, 1000000));
  // the default minimum yields to a smaller maximum; an explicit one must not exceed it
  p.min_revolutions = static_cast<int>(
      num.integer_or("min_revolutions", std::min(3, p.max_revolutions), 1, 1000000));
  p.harmonic_tolerance = deg_to_rad(
      num.checked("harmonic_tolerance_deg", num.number_or("harmonic_tolerance_deg", 0.002), true));
  p.load_tolerance = num.checked("load_tolerance", num.number_or("load_tolerance", 2e-5), true);
  p.averaging_revolutions = static_cast<int>(num.integer_or("averaging_revolutions", 1, 1, 1000));
  if (p.averaging_revolutions > 1 && c.method != trim_method::march)
    num.fail("averaging_revolutions",
             "windowed periodicity needs trim.method = \"march\" (the Newton trim compares "
             "single revolutions)");
  if (p.min_revolutions > p.max_revolutions)
    num.fail("min_revolutions",
             "must not exceed max_revolutions (" + std::to_string(p.max_revolutions) + ")");
  c.settings.aero.small_angle = num.boolean_or("small_angle_aerodynamics", false);
  for (const char* key : {"newton_tolerance", "rho_inf"})
    if (num.has(key) && !beam)
      c.notes.push_back(num.where(key) +
                        "applies to the beam blade (blade.model = \"beam\") "
                        "only: ignored");
  c.blade.beam_integrator.tolerance =
      num.checked("newton_tolerance",
                  num.number_or("newton_tolerance", info(c.wake.kind).frozen ? 1e-9 : 1e-5), true);
  c.blade.beam_integrator.rho_inf = num.number_or("rho_inf", c.blade.beam_integrator.rho_inf);

  // The library's own checks (cross-key constraints), reported against the keys they concern.
  std::map<std::string, case_key> keys{
      {"planform.radius", {&rotor, "radius"}},
      {"planform.root_cutout", {&rotor, "root_cutout"}},
      {"planform.chord", {&rotor, "chord"}},
      {"planform.twist", {&rotor, "twist_deg"}},
      {"planform.stations", {&rotor, "stations"}},
      {"hub.flap_hinge_offset", {&hub, "flap_hinge_offset"}},
      {"hub.lag_hinge_offset", {&hub, "lag_hinge_offset"}},
      {"controls.omega", {&op, omega ? "omega" : "rpm"}},
      {"controls.collective", {&ctl, "collective_deg"}},
      {"controls.a1_cyclic", {&ctl, "cyclic_cos_deg"}},
      {"controls.b1_cyclic", {&ctl, "cyclic_sin_deg"}},
      {"flight_condition.speed", {&op, mu ? "advance_ratio" : "speed"}},
      {"solver_settings.steps_per_revolution", {&num, "steps_per_revolution"}},
      {"solver_settings.coupling.iterations", {&wk, "coupling_iterations"}},
      {"solver_settings.coupling.tolerance", {&wk, "coupling_tolerance"}},
      {"solver_settings.coupling.relaxation", {&wk, "coupling_relaxation"}},
      {"vortex_particles_params.overlap", {&wk, "overlap"}},
      {"vortex_particles_params.particles_per_step", {&wk, "particles_per_step"}},
      {"vortex_particles_params.filament_core", {&wk, "filament_core"}},
      {"vortex_particles_params.removal_distance", {&wk, "removal_radii"}},
      {"field_dynamics_params.relaxation", {&wk, "relaxation"}},
      {"flight_condition.shaft_tilt", {&op, "shaft_tilt_deg"}},
      {"flight_condition.density", {&op, "density"}},
      {"flight_condition.speed_of_sound", {&op, "speed_of_sound"}},
      {"flight_condition.gravity", {&op, "gravity"}},
      {"frozen_params.relaxation_revs", {&wk, "relaxation_revs"}},
      {"frozen_params.loss_floor", {&wk, "loss_floor"}},
      {"generalized_alpha.tolerance", {&num, "newton_tolerance"}},
      {"generalized_alpha.rho_inf", {&num, "rho_inf"}},
      {"planform.solidity", {&rotor, "chord"}},
      {"trim.lift_slope", {&trim, "lift_slope"}},
      {"trim.target", {&trim, "target"}},
      {"trim.method", {&trim, "method"}},
  };
  for (const char* h : {"flap", "lag"}) {
    const std::string hs = h;
    for (const char* prefix : {"rigid_hinged_params.", "elastic_blade_params."}) {
      keys[prefix + hs + ".spring"] = {&hub, hs + "_spring"};
      keys[prefix + hs + ".damper"] = {&hub, hs + "_damper"};
      keys[prefix + hs + ".preset"] = {&hub, hs == "flap" ? "precone_deg" : hs};
      keys[prefix + hs] = {&hub, hs};
    }
  }
  keys["rigid_hinged_params.mass_per_length"] = {&mass, "mass_per_length"};
  keys["rigid_hinged_params.flap_first_moment"] = {&mass, "flap_first_moment"};
  keys["rigid_hinged_params.flap_inertia"] = {&mass, "flap_inertia"};
  keys["elastic_blade_params.root_offset"] = {&hub, "flap_hinge_offset"};
  keys["elastic_blade_params.elements"] = {&bl, "elements"};
  keys["elastic_blade_params.stiffness_scale"] = {&bl, "stiffness_scale"};
  const std::pair<const char*, const char*> section_keys[] = {
      {"ea", "EA"},
      {"ga2", "GA2"},
      {"ga3", "GA3"},
      {"gj", "GJ"},
      {"ei2", "EI2"},
      {"ei3", "EI3"},
      {"mass_per_length", "mass_per_length"},
      {"inertia[0]", "inertia"},
      {"inertia[1]", "inertia"},
      {"inertia[2]", "inertia"}};
  for (const auto& [lib, key] : section_keys)
    keys[std::string("elastic_blade_params.section.") + lib] = {&section, key};
  const case_key blade_key = beam ? case_key{&bl, "model"} : case_key{&rotor, "radius"};
  detail::validate_as(keys, blade_key, [&] {
    std::visit(
        [](const auto& bp) {
          using P = std::remove_cvref_t<decltype(bp)>;
          if constexpr (std::is_same_v<P, blade::rigid_hinged_params>)
            blade::rigid_hinged check(bp);
          else
            blade::elastic_blade check(bp);
        },
        c.blade.params);
  });
  detail::validate_as(keys, {&ctl, "collective_deg"}, [&] { c.control.validate(); });
  detail::validate_as(keys, {&op, "shaft_tilt_deg"}, [&] { c.flight.validate(); });
  detail::validate_as(keys, {&num, "steps_per_revolution"}, [&] { c.settings.validate(); });
  detail::validate_as(keys, {&num, "newton_tolerance"},
                      [&] { c.blade.beam_integrator.validate(); });
  detail::validate_as(keys, {&wk, "model"}, [&] {
    if (info(c.wake.kind).frozen)
      c.wake.frozen.validate();
    else
      c.wake.particles.validate();
  });
  detail::validate_as(keys, {&trim, "target"}, [&] { c.trim.validate(); });
  detail::validate_as(keys, {&rotor, "radius"}, [&] { c.validate(); });
  c.model_keys = detail::model_keys(doc.root());
  return c;
}

}  // namespace azimuth::io
