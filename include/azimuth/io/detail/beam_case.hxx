// Definitions of the beam case reader, runner and CSV writer (toml++). Compiled in every
// translation unit (header-only), or once (AZIMUTH_BEAM_SEPARATE_COMPILATION,
// detail/config.hpp).
#pragma once

#include <chrono>
#include <cmath>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "azimuth/io/beam_case.hpp"
#include "azimuth/io/csv.hpp"
#include "azimuth/io/toml_errors.hpp"

namespace azimuth::io {

namespace detail_beam_case {

using table_reader = toml_table_reader;

/// Records the 1-based line of every key and table of the document ("section.EA",
/// "segment[1].end", "segment[1]"), where a model error (parameter_error) is reported.
inline void record_lines(beam_case& c, const toml::table& t, const std::string& prefix) {
  for (auto&& [k, v] : t) {
    const std::string name =
        prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    const auto line = k.source().begin ? k.source().begin.line : v.source().begin.line;
    c.lines[name] = static_cast<std::size_t>(line);
    if (const auto* sub = v.as_table()) {
      record_lines(c, *sub, name);
    } else if (const auto* a = v.as_array(); a && a->is_array_of_tables()) {
      for (std::size_t i = 0; i < a->size(); ++i) {
        const std::string el = name + "[" + std::to_string(i) + "]";
        c.lines[el] = static_cast<std::size_t>((*a)[i].source().begin.line);
        record_lines(c, *(*a)[i].as_table(), el);
      }
    }
  }
}

inline vec3 vector3(table_reader& t, std::string_view key) {
  const auto v = t.numbers(key, 3);
  return {v[0], v[1], v[2]};
}

inline blade::mat6 matrix6(table_reader& t, std::string_view key) {
  const toml::node& n = t.require(key);
  const auto* a = n.as_array();
  if (!a || a->size() != 6) t.fail_at(n, std::string(key), "expected 6 rows of 6 numbers");
  blade::mat6 m;
  for (int i = 0; i < 6; ++i) {
    const auto r = t.numbers_of((*a)[i], std::string(key) + "[" + std::to_string(i) + "]", 6);
    for (int j = 0; j < 6; ++j) m(i, j) = r[j];
  }
  return m;
}

inline double positive(table_reader& t, std::string_view key) {
  return t.checked(key, t.number(key), true);
}

inline blade::beam_section read_section(table_reader& t) {
  t.expect({"EA", "GA2", "GA3", "GJ", "EI2", "EI3", "stiffness", "compliance", "mass_per_length",
            "inertia", "center_of_mass", "mass"});
  static const char* diag[6] = {"EA", "GA2", "GA3", "GJ", "EI2", "EI3"};
  int nd = 0;
  for (auto d : diag) nd += t.has(d);
  const int forms = (nd > 0) + t.has("stiffness") + t.has("compliance");
  if (forms != 1)
    t.document().fail(t.name(), t.line_of(""),
                      forms == 0 ? "missing the stiffness: give EA, GA2, GA3, GJ, EI2, EI3, "
                                   "or stiffness = 6x6, or compliance = 6x6"
                                 : "give exactly one of: the six diagonal stiffnesses, "
                                   "stiffness = 6x6, compliance = 6x6");
  blade::mat6 mass = blade::mat6::Zero();
  if (t.has("mass")) {
    for (const char* k : {"mass_per_length", "inertia", "center_of_mass"})
      if (t.has(k))
        t.fail(k, "give either mass = 6x6 or mass_per_length / inertia / center_of_mass");
    mass = matrix6(t, "mass");
  } else {
    const double m = t.checked("mass_per_length", t.number_or("mass_per_length", 0.0), false);
    vec3 in = vec3::Zero(), cg = vec3::Zero();
    if (t.has("inertia")) {
      in = vector3(t, "inertia");
      if (in.minCoeff() < 0) t.fail("inertia", "must be >= 0");
    }
    if (t.has("center_of_mass")) {
      const auto v = t.numbers("center_of_mass", 2);
      cg = vec3(0, v[0], v[1]);
    }
    mass = blade::beam_section::mass_matrix(m, cg, in.asDiagonal());
  }
  if (nd > 0) {
    double v[6];
    for (int k = 0; k < 6; ++k) {
      if (!t.has(diag[k]))
        t.fail(diag[k], "missing (the diagonal form needs all of EA, GA2, GA3, GJ, EI2, EI3)");
      v[k] = t.number(diag[k]);
      if (!(v[k] > 0))
        t.fail(diag[k],
               "must be > 0, got " + azimuth::detail::fmt(v[k]) + " (a singular stiffness)");
    }
    blade::beam_section s =
        blade::beam_section::diagonal(v[0], v[1], v[2], v[3], v[4], v[5], 0, vec3::Zero());
    s.mass = mass;
    return s;
  }
  if (t.has("stiffness")) {
    const blade::mat6 k = matrix6(t, "stiffness");
    try {
      return blade::beam_section::from_stiffness(k, mass, t.key_path("stiffness"));
    } catch (const parameter_error& e) {
      t.fail("stiffness", e.what());
    }
  }
  blade::beam_section s;
  s.compliance = matrix6(t, "compliance");
  s.mass = mass;
  return s;
}

inline blade::end_condition read_end(table_reader& root, const char* name,
                                     blade::end_condition deflt) {
  if (!root.has(name)) return deflt;
  table_reader t(root.document(), root.table(name, false), name);
  t.expect({"condition", "hinge_axes"});
  const std::string kind = t.choice("condition", {"clamped", "free", "pinned", "hinged"});
  if (kind != "hinged") {
    if (t.has("hinge_axes")) t.fail("hinge_axes", "only for condition = \"hinged\"");
    if (kind == "clamped") return blade::end_condition::clamped();
    if (kind == "free") return blade::end_condition::free();
    return blade::end_condition::pinned();
  }
  if (!t.has("hinge_axes"))
    t.fail_at(*t.get("condition"), "hinge_axes", "missing (hinged needs one or two axes)");
  const toml::node& ax = *t.get("hinge_axes");
  const auto* arr = ax.as_array();
  if (!arr || arr->empty() || arr->size() > 2)
    t.fail("hinge_axes", "expected one or two axes, e.g. [[0.0, 1.0, 0.0]]");
  std::vector<vec3> axes;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const auto v = t.numbers_of((*arr)[i], "hinge_axes[" + std::to_string(i) + "]", 3);
    axes.emplace_back(v[0], v[1], v[2]);
  }
  try {
    return blade::end_condition::hinged(axes);
  } catch (const parameter_error& e) {
    t.fail("hinge_axes", e.what());
  }
}

/// The largest number of transient steps a case may ask for (an int counts them).
inline constexpr long max_transient_steps = 100000000;

inline void parse(beam_case& c, const toml_document& doc) {
  record_lines(c, doc.root(), "");
  table_reader root(doc, &doc.root(), "");
  root.expect({"title", "analysis", "segment", "section", "root", "tip", "load", "distributed_load",
               "rotation", "gravity", "static", "modal", "transient", "solver"});
  c.title = root.string_or("title", "");
  if (!root.has("analysis")) doc.fail("analysis", 1, "missing (static | modal | transient)");
  const std::string kind = root.choice("analysis", {"static", "modal", "transient"});
  c.analysis = kind == "static"  ? beam_case::analysis_kind::static_analysis
               : kind == "modal" ? beam_case::analysis_kind::modal
                                 : beam_case::analysis_kind::transient;
  auto& p = c.params;
  const bool has_global = root.has("section");
  if (has_global) {
    table_reader st(doc, root.table("section", true), "section");
    p.sections.push_back(read_section(st));
    c.section_keys.push_back("section");
  }
  if (!root.has("segment")) doc.fail("segment", 1, "missing: give one or more [[segment]] tables");
  const auto segs = root.tables("segment");
  if (segs.empty()) root.fail("segment", "expected one or more [[segment]] tables");
  int total_elements = 0;
  for (std::size_t k = 0; k < segs.size(); ++k) {
    const std::string key = "segment[" + std::to_string(k) + "]";
    table_reader t(doc, segs[k], key);
    t.expect({"kind", "start", "end", "tangent", "center", "angle_deg", "elements", "twist_deg",
              "up", "section"});
    blade::beam_segment sg;
    if (!t.has("kind")) t.fail("kind", "missing (line | arc)");
    const bool arc = t.choice("kind", {"line", "arc"}) == "arc";
    const std::string form = std::string("kind = \"") + (arc ? "arc" : "line") + "\"";
    sg.kind = arc ? blade::beam_segment::shape::arc : blade::beam_segment::shape::line;
    if (t.has("start")) {
      if (k > 0)
        t.fail("start",
               "only the first segment has a start (each segment starts where the previous "
               "ended)");
      p.origin = vector3(t, "start");
    }
    const auto need = [&](const char* name) {
      if (!t.has(name)) t.fail(name, "missing (needed for " + form + ")");
    };
    const auto forbid = [&](const char* name) {
      if (t.has(name)) t.fail(name, "not used by " + form);
    };
    if (arc) {
      forbid("end");
      need("tangent");
      need("center");
      need("angle_deg");
      sg.tangent = vector3(t, "tangent");
      sg.center = vector3(t, "center");
      sg.angle = deg_to_rad(positive(t, "angle_deg"));
    } else {
      forbid("tangent");
      forbid("center");
      forbid("angle_deg");
      need("end");
      sg.end = vector3(t, "end");
    }
    need("elements");
    sg.elements = static_cast<int>(t.integer("elements", 1, 100000));
    total_elements += sg.elements;
    if (t.has("twist_deg")) {
      const auto tw = t.numbers("twist_deg", 2);
      sg.twist_start = deg_to_rad(tw[0]);
      sg.twist_end = deg_to_rad(tw[1]);
    }
    if (t.has("up")) sg.up = vector3(t, "up");
    if (t.has("section")) {
      table_reader st(doc, t.table("section", true), key + ".section");
      p.sections.push_back(read_section(st));
      c.section_keys.push_back(key + ".section");
      sg.section = static_cast<int>(p.sections.size()) - 1;
    } else if (!has_global) {
      doc.fail("section", t.line_of(""),
               "missing: give a [section] table (or a section in every segment)");
    } else {
      sg.section = 0;
    }
    p.segments.push_back(sg);
  }
  p.root = read_end(root, "root", blade::end_condition::clamped());
  p.tip = read_end(root, "tip", blade::end_condition::free());
  const auto loads = root.tables("load");
  for (std::size_t k = 0; k < loads.size(); ++k) {
    table_reader t(doc, loads[k], "load[" + std::to_string(k) + "]");
    t.expect({"at", "force", "moment", "follower"});
    blade::point_load pl;
    if (!t.has("at")) t.fail("at", "missing (tip | root | node index)");
    if (t.get("at")->is_string()) {
      pl.node = t.choice("at", {"tip", "root"}) == "tip" ? total_elements : 0;
    } else {
      const toml::node& at = *t.get("at");
      if (!at.is_integer())
        t.fail("at", "expected \"tip\", \"root\" or a node index, found " +
                         std::string(toml_type_name(at)));
      const auto nd = *at.value<std::int64_t>();
      if (nd < 0 || nd > total_elements)
        t.fail("at", "node " + std::to_string(nd) + " does not exist (nodes 0.." +
                         std::to_string(total_elements) + ")");
      pl.node = static_cast<int>(nd);
    }
    if (t.has("force")) pl.force = vector3(t, "force");
    if (t.has("moment")) pl.moment = vector3(t, "moment");
    pl.follower = t.boolean_or("follower", false);
    p.point_loads.push_back(pl);
  }
  const auto dloads = root.tables("distributed_load");
  for (std::size_t k = 0; k < dloads.size(); ++k) {
    table_reader t(doc, dloads[k], "distributed_load[" + std::to_string(k) + "]");
    t.expect({"from", "to", "force", "moment", "follower"});
    blade::distributed_load dl;
    dl.s_begin = t.number_or("from", dl.s_begin);
    dl.s_end = t.number_or("to", dl.s_end);
    if (t.has("force")) dl.force = vector3(t, "force");
    if (t.has("moment")) dl.moment = vector3(t, "moment");
    dl.follower = t.boolean_or("follower", false);
    p.distributed_loads.push_back(dl);
  }
  if (root.has("rotation")) {
    table_reader t(doc, root.table("rotation", false), "rotation");
    t.expect({"omega"});
    if (t.has("omega")) p.omega = vector3(t, "omega");
  }
  if (root.has("gravity")) p.gravity = vector3(root, "gravity");
  if (root.has("static")) {
    table_reader t(doc, root.table("static", false), "static");
    t.expect({"load_factors"});
    if (t.has("load_factors")) {
      c.load_factors = t.numbers("load_factors");
      if (c.load_factors.empty()) t.fail("load_factors", "needs at least one factor");
    }
  }
  if (root.has("modal")) {
    table_reader t(doc, root.table("modal", false), "modal");
    t.expect({"modes", "method"});
    c.modes = static_cast<int>(t.integer_or("modes", c.modes, 1, 1000));
    const auto s = t.choice_or("method", "auto", {"auto", "dense", "arnoldi"});
    c.modal_method = s == "dense"     ? blade::modal_method::dense
                     : s == "arnoldi" ? blade::modal_method::arnoldi
                                      : blade::modal_method::automatic;
  }
  if (c.analysis == beam_case::analysis_kind::transient && !root.has("transient"))
    doc.fail("transient", 1, "missing: analysis = \"transient\" needs a [transient] table");
  if (root.has("transient")) {
    table_reader t(doc, root.table("transient", false), "transient");
    t.expect({"dt", "steps", "initial", "rho_inf", "output_every"});
    c.dt = positive(t, "dt");
    const toml::node& st = t.require("steps");
    if (!st.is_integer())
      t.fail("steps", "expected an integer, found " + std::string(toml_type_name(st)));
    const auto ns = *st.value<std::int64_t>();
    if (ns < 1) t.fail("steps", "must be >= 1, got " + std::to_string(ns));
    if (ns > max_transient_steps)
      t.fail("steps", "must be at most " + std::to_string(max_transient_steps) + ", got " +
                          std::to_string(ns) +
                          ": split the run into several cases, or take a longer dt");
    c.steps = static_cast<int>(ns);
    if (!std::isfinite(c.dt * static_cast<double>(c.steps)))
      t.fail("dt", "dt times steps (the end time) is not finite");
    c.released = t.choice_or("initial", "rest", {"rest", "released"}) == "released";
    if (t.has("rho_inf")) {
      c.transient.rho_inf = t.number("rho_inf");
      if (c.transient.rho_inf < 0 || c.transient.rho_inf > 1)
        t.fail("rho_inf", "must be in [0, 1]");
    }
    c.output_every = static_cast<int>(t.integer_or("output_every", 1, 1, max_transient_steps));
  }
  if (root.has("solver")) {
    table_reader t(doc, root.table("solver", false), "solver");
    t.expect({"tolerance", "max_iterations", "max_bisections"});
    if (t.has("tolerance")) c.newton.tolerance = positive(t, "tolerance");
    c.newton.max_iterations =
        static_cast<int>(t.integer_or("max_iterations", c.newton.max_iterations, 1, 100000));
    c.newton.max_bisections =
        static_cast<int>(t.integer_or("max_bisections", c.newton.max_bisections, 0, 60));
    c.transient.newton.tolerance = c.newton.tolerance;
    if (t.has("max_iterations")) c.transient.newton.max_iterations = c.newton.max_iterations;
  }
  if (c.analysis != beam_case::analysis_kind::static_analysis) {
    bool mass = false;
    for (const auto& s : p.sections) mass = mass || !s.mass.isZero(0);
    if (!mass)
      doc.fail("section.mass_per_length", c.line_of("section"),
               "a " + kind + " analysis needs mass (mass_per_length > 0)");
  }
}

}  // namespace detail_beam_case

AZIMUTH_BEAM_DECL beam_case parse_beam_case(std::string_view text, const std::string& path) {
  beam_case c;
  c.path = path;
  const toml_document doc = toml_document::parse(text, path);
  detail_beam_case::parse(c, doc);
  return c;
}

AZIMUTH_BEAM_DECL beam_case read_beam_case(const std::string& path) {
  const toml_document doc = toml_document::parse_file(path);
  beam_case c;
  c.path = path;
  detail_beam_case::parse(c, doc);
  return c;
}

AZIMUTH_BEAM_DECL blade::hodges_beam make_beam(const beam_case& c) {
  try {
    return blade::hodges_beam(c.params);
  } catch (const parameter_error& e) {
    c.rethrow(e);
  }
}

AZIMUTH_BEAM_DECL beam_case_result run_beam_case(const beam_case& c, const blade::hodges_beam& beam,
                                                 const beam_progress_fn& progress) {
  using kind = beam_case::analysis_kind;
  using azimuth::detail::fmt;
  beam_case_result out;
  auto ws = beam.make_workspace();
  auto s = beam.rest_state();
  // what failed, for a divergence_error: "<case>: <where>: <the solver's message>"
  const auto failed = [&](const std::string& where, const divergence_error& e) {
    throw divergence_error(c.path + ": " + where + ": " + e.what());
  };
  try {
    if (c.analysis == kind::transient) beam.validate_time_step(c.dt);
    if (c.analysis == kind::static_analysis) {
      for (double f : c.load_factors) {
        try {
          beam.solve_static(s, ws, f, c.newton);
        } catch (const divergence_error& e) {
          failed("static solve at load factor " + fmt(f) + " ([static] load_factors)", e);
        }
        out.newton_iterations += ws.iterations();
        out.factors.push_back(f);
        out.states.push_back(s);
      }
      return out;
    }
    // The steady state the modal and transient analyses start from: under the loads (reached
    // through [static] load_factors) for modal and "released", without them for "rest".
    const bool loaded = c.analysis == kind::modal || c.released;
    const bool needs_solve = loaded || c.params.omega.norm() > 0;
    const std::string purpose = c.analysis == kind::modal
                                    ? "the steady state of the modal analysis"
                                    : "the steady state the transient starts from";
    if (needs_solve) {
      const std::vector<double> factors = loaded ? c.load_factors : std::vector<double>{0.0};
      for (double f : factors) {
        try {
          beam.solve_static(s, ws, f, c.newton);
        } catch (const divergence_error& e) {
          failed(purpose + ", load factor " + fmt(f), e);
        }
      }
      out.newton_iterations += ws.iterations();
    }
    out.steady = s;
    if (c.analysis == kind::modal) {
      try {
        out.modes = blade::beam_modes(beam, s, ws, c.modes, c.modal_method);
      } catch (const divergence_error& e) {
        failed("modal analysis", e);
      }
      return out;
    }
    // Transient: loads on ("rest") or off ("released") from t = 0.
    const blade::beam_drive drive = beam.drive(c.released ? 0.0 : 1.0);
    s.time = 0;
    s.work = 0;
    try {
      beam.start_transient(s, ws, drive);
    } catch (const divergence_error& e) {
      failed("the initial rates of the transient", e);
    }
    const int tip = beam.node_count() - 1;
    auto sample = [&] {
      beam_sample b;
      b.t = s.time;
      b.tip_displacement = beam.displacement(s, tip);
      b.tip_rotation = beam.rotation_vectors(s).back();
      b.kinetic_energy = beam.kinetic_energy(s);
      b.strain_energy = beam.strain_energy(s);
      b.work = s.work;
      out.history.push_back(b);
    };
    sample();
    out.states.push_back(s);
    out.state_times.push_back(s.time);
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 1; k <= c.steps; ++k) {
      try {
        beam.step(s, ws, c.dt, drive, blade::no_station_loads{}, c.transient);
      } catch (const divergence_error& e) {
        failed("transient step " + std::to_string(k) + " of " + std::to_string(c.steps), e);
      }
      out.newton_iterations += ws.iterations();
      sample();
      if (k % c.output_every == 0) {
        out.states.push_back(s);
        out.state_times.push_back(s.time);
      }
      if (progress)
        progress({k, c.steps, s.time,
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()});
    }
  } catch (const parameter_error& e) {
    c.rethrow(e);
  }
  return out;
}

AZIMUTH_BEAM_DECL void write_beam_csv(const beam_case& c, const blade::hodges_beam& beam,
                                      const beam_case_result& r, const std::string& path) {
  using kind = beam_case::analysis_kind;
  if (c.analysis == kind::static_analysis) {
    csv_writer w(path,
                 {"load_factor", "node", "s", "x", "y", "z", "ux", "uy", "uz", "rx", "ry", "rz"});
    for (std::size_t k = 0; k < r.states.size(); ++k) {
      const auto rot = beam.rotation_vectors(r.states[k]);
      for (int i = 0; i < beam.node_count(); ++i) {
        const vec3 x = beam.node_position(i), u = beam.displacement(r.states[k], i);
        w.write_row({field(r.factors[k]), std::to_string(i), field(beam.node_s(i)), field(x.x()),
                     field(x.y()), field(x.z()), field(u.x()), field(u.y()), field(u.z()),
                     field(rot[i].x()), field(rot[i].y()), field(rot[i].z())});
      }
    }
  } else if (c.analysis == kind::modal) {
    csv_writer w(path,
                 {"mode", "omega_rad_s", "frequency_hz", "damping_ratio", "kind", "dominant"});
    for (std::size_t k = 0; k < r.modes.size(); ++k)
      w.write_row({std::to_string(k + 1), field(r.modes[k].frequency),
                   field(r.modes[k].frequency / (2 * pi)), field(r.modes[k].damping_ratio),
                   blade::to_string(r.modes[k].kind), blade::to_string(r.modes[k].dominant)});
  } else {
    csv_writer w(
        path, {"t", "ux", "uy", "uz", "rx", "ry", "rz", "kinetic_energy", "strain_energy", "work"});
    for (const auto& h : r.history)
      w.write_row({field(h.t, 10), field(h.tip_displacement.x()), field(h.tip_displacement.y()),
                   field(h.tip_displacement.z()), field(h.tip_rotation.x()),
                   field(h.tip_rotation.y()), field(h.tip_rotation.z()),
                   field(h.kinetic_energy, 12), field(h.strain_energy, 12), field(h.work, 12)});
  }
}

}  // namespace azimuth::io
