// Definitions of hodges_beam: construction, validation, workspaces. Compiled
// in every translation unit (header-only), or once (AZIMUTH_BEAM_SEPARATE_COMPILATION,
// detail/config.hpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <string>

#include "azimuth/blade/hodges_beam/hodges_beam.hpp"

namespace azimuth::blade {

namespace detail_beam {

inline void check_section(const beam_section& s, const std::string& name) {
  const auto check = [&](const mat6& m, const std::string& what) {
    if (!m.allFinite()) throw parameter_error(name + "." + what, "has a non-finite entry");
    const double scale = m.cwiseAbs().maxCoeff();
    if ((m - m.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale)
      throw parameter_error(name + "." + what, "must be symmetric");
    if (scale > 0) {
      std::array<double, 36> a;
      for (int i = 0; i < 36; ++i) a[i] = m(i / 6, i % 6);
      if (azimuth::detail::beam::symmetric_eigen_range(a).first < -1e-10 * scale)
        throw parameter_error(name + "." + what, "must be positive semi-definite");
    }
  };
  check(s.compliance, "compliance");
  check(s.mass, "mass");
}

/// The largest ratio of a section's stiffnesses, all in N m^2 (EA L^2, GA2 L^2, GA3 L^2, GJ, EI2,
/// EI3 with L the beam's length, from the compliance diagonal) that the beam's equations resolve
/// in double precision with digits to spare: beyond it the soft components are round-off.
inline constexpr double max_stiffness_ratio = 1e15;

/// Throws parameter_error("<name>.<EA|GA2|GA3|GJ|EI2|EI3>") naming the softest component of a
/// section whose stiffnesses span more than max_stiffness_ratio on a beam of length `length`.
inline void check_stiffness_spread(const beam_section& s, const std::string& name, double length) {
  static const char* comp[6] = {"EA", "GA2", "GA3", "GJ", "EI2", "EI3"};
  int soft = -1, stiff = -1;
  double lo = 0, hi = 0;
  for (int k = 0; k < 6; ++k) {
    const double c = s.compliance(k, k);
    if (!(c > 0)) continue;  // a rigid component
    const double v = (k < 3 ? length * length : 1.0) / c;
    if (soft < 0 || v < lo) soft = k, lo = v;
    if (stiff < 0 || v > hi) stiff = k, hi = v;
  }
  if (soft < 0 || hi <= max_stiffness_ratio * lo) return;
  using azimuth::detail::fmt;
  throw parameter_error(
      name + "." + comp[soft],
      std::string("the stiffness ") + comp[soft] + " = " +
          fmt(soft < 3 ? lo / (length * length) : lo) + (soft < 3 ? " N" : " N m^2") + " is " +
          fmt(lo / hi) + " of " + comp[stiff] + (stiff < 3 ? " L^2" : "") + " = " + fmt(hi) +
          " N m^2 (L = " + fmt(length) +
          " m, the beam's length): the section's stiffnesses span more than " +
          fmt(max_stiffness_ratio) +
          ", beyond what double precision resolves in the beam's equations (the soft "
          "component's deformation would be round-off). Make it stiffer, or the stiff one "
          "rigid (a zero row of the compliance)");
}

inline void check_axes(const mat3& a, const std::string& name) {
  if (!a.allFinite() || (a.transpose() * a - mat3::Identity()).cwiseAbs().maxCoeff() > 1e-9 ||
      a.determinant() < 0)
    throw parameter_error(name, "must be a right-handed orthonormal basis");
}

}  // namespace detail_beam

AZIMUTH_BEAM_DECL hodges_beam::hodges_beam(hodges_beam_params p) : p_(std::move(p)) {
  using namespace azimuth::detail::beam;
  if (p_.sections.empty()) throw parameter_error("section", "at least one section is needed");
  for (std::size_t k = 0; k < p_.sections.size(); ++k)
    detail_beam::check_section(p_.sections[k], "section[" + std::to_string(k) + "]");
  if (!p_.omega.allFinite()) throw parameter_error("rotation.omega", "must be finite");
  if (!p_.gravity.allFinite()) throw parameter_error("gravity", "must be finite");
  detail_beam::check_axes(p_.root.translation_axes, "root.translation_axes");
  detail_beam::check_axes(p_.root.rotation_axes, "root.rotation_axes");
  detail_beam::check_axes(p_.tip.translation_axes, "tip.translation_axes");
  detail_beam::check_axes(p_.tip.rotation_axes, "tip.rotation_axes");
  sys_.line = build_reference_line(p_);
  const auto& line = sys_.line;
  for (std::size_t k = 0; k < p_.sections.size(); ++k)
    detail_beam::check_stiffness_spread(p_.sections[k], "section[" + std::to_string(k) + "]",
                                        line.length);
  const int n_el = static_cast<int>(line.elements.size());
  for (const auto& eg : line.elements) {
    if (!(eg.length > 1e-12 * line.length))
      throw parameter_error("segment[" + std::to_string(eg.segment) + "].elements",
                            "gives an element of zero length");
    element_data ed;
    ed.length = eg.length;
    ed.chord = eg.chord;
    ed.cab = eg.cab;
    const auto& sec = p_.sections[line.segments[eg.segment].section];
    ed.compliance = sec.compliance;
    ed.mass = sec.mass;
    sys_.elements.push_back(ed);
  }
  sys_.nodes.assign(n_el + 1, node_condition{});
  sys_.nodes.front() = make_node_condition(p_.root);
  sys_.nodes.back() = make_node_condition(p_.tip);
  sys_.loads.assign(n_el, element_loads{});
  sys_.point.assign(n_el + 1, node_loads{});
  for (std::size_t k = 0; k < p_.point_loads.size(); ++k) {
    const auto& pl = p_.point_loads[k];
    const std::string name = "load[" + std::to_string(k) + "]";
    if (pl.node < 0 || pl.node > n_el)
      throw parameter_error(name + ".at", "node " + std::to_string(pl.node) +
                                              " does not exist (nodes 0.." + std::to_string(n_el) +
                                              ")");
    if (!pl.force.allFinite() || !pl.moment.allFinite())
      throw parameter_error(name, "force and moment must be finite");
    auto& nl = sys_.point[pl.node];
    (pl.follower ? nl.ff : nl.f) += pl.force;
    (pl.follower ? nl.mf : nl.m) += pl.moment;
  }
  for (std::size_t k = 0; k < p_.distributed_loads.size(); ++k) {
    const auto& dl = p_.distributed_loads[k];
    const std::string name = "distributed_load[" + std::to_string(k) + "]";
    const double a = dl.s_begin, b = dl.s_end > dl.s_begin ? dl.s_end : line.length;
    if (!(a >= 0) || !(b <= line.length * (1 + 1e-12)) || !(b > a))
      throw parameter_error(name + ".from", "the range must lie within the beam [0, " +
                                                azimuth::detail::fmt(line.length) + "]");
    if (!dl.force.allFinite() || !dl.moment.allFinite())
      throw parameter_error(name, "force and moment must be finite");
    for (int e = 0; e < n_el; ++e) {
      const auto& eg = line.elements[e];
      const double lo = std::max(a, eg.s0), hi = std::min(b, eg.s1);
      if (!(hi > lo)) continue;
      const double w2 =
          ((hi - eg.s0) * (hi - eg.s0) - (lo - eg.s0) * (lo - eg.s0)) / (2 * eg.length);
      const double w1 = (hi - lo) - w2;
      auto& el = sys_.loads[e];
      (dl.follower ? el.ff1 : el.f1) += w1 * dl.force;
      (dl.follower ? el.ff2 : el.f2) += w2 * dl.force;
      (dl.follower ? el.mf1 : el.m1) += w1 * dl.moment;
      (dl.follower ? el.mf2 : el.m2) += w2 * dl.moment;
    }
  }
  sys_.build_masses();
  sys_.build_structure();
  sys_.build_scales(p_.omega.norm());
  const auto& pat = sys_.pattern;
  value_scale_.resize(pat.nonZeros());
  for (int j = 0; j < pat.outerSize(); ++j)
    for (int q = pat.outerIndexPtr()[j]; q < pat.outerIndexPtr()[j + 1]; ++q)
      value_scale_[q] = sys_.col_ref[j] / sys_.row_ref[pat.innerIndexPtr()[q]];
}

AZIMUTH_BEAM_DECL beam_drive hodges_beam::drive(double load_factor) const {
  beam_drive d;
  d.omega = p_.omega;
  d.gravity = p_.gravity;
  d.load_factor = load_factor;
  d.root_value = p_.root.value;
  d.tip_value = p_.tip.value;
  return d;
}

AZIMUTH_BEAM_DECL azimuth::detail::beam::eval_input hodges_beam::input(const beam_drive& d) const {
  azimuth::detail::beam::eval_input in;
  in.omega = d.omega;
  in.omega_dot = d.omega_dot;
  in.gravity = d.gravity;
  in.load_factor = d.load_factor;
  in.root_value = d.root_value;
  in.root_rate = d.root_rate;
  in.tip_value = d.tip_value;
  in.tip_rate = d.tip_rate;
  return in;
}

AZIMUTH_BEAM_DECL hodges_beam::state hodges_beam::rest_state() const {
  state s;
  s.x = vecx::Zero(sys_.size());
  s.x_dot = vecx::Zero(sys_.size());
  for (int i = 0; i < node_count(); ++i) {
    const int o = sys_.node_offset(i);
    s.x.segment<3>(o + 6) = p_.omega.cross(sys_.line.node_position[i]);
    s.x.segment<3>(o + 9) = p_.omega;
  }
  return s;
}

AZIMUTH_BEAM_DECL hodges_beam::workspace hodges_beam::make_workspace(
    std::vector<load_station> st) const {
  workspace ws;
  const int n = sys_.size();
  ws.jac_ = sys_.pattern;
  for (vecx* v : {&ws.r_, &ws.dx_, &ws.x1_, &ws.xd1_, &ws.xa_, &ws.xda_, &ws.xsave_, &ws.xdsave_})
    *v = vecx::Zero(n);
  ws.scratch_.resize(node_count());
  ws.extra_.assign(element_count(), azimuth::detail::beam::element_loads{});
  const double len = length();
  for (std::size_t j = 0; j < st.size(); ++j) {
    const std::string name = "load_station[" + std::to_string(j) + "]";
    require_positive(st[j].width, (name + ".width").c_str());
    if (!(st[j].s >= 0 && st[j].s <= len * (1 + 1e-12)))
      throw parameter_error(name + ".s",
                            "must lie on the beam [0, " + azimuth::detail::fmt(len) + "]");
    const double a = std::max(0.0, st[j].s - 0.5 * st[j].width);
    const double b = std::min(len, st[j].s + 0.5 * st[j].width);
    std::vector<workspace::transfer> tr;
    for (int e = 0; e < element_count(); ++e) {
      const auto& eg = sys_.line.elements[e];
      const double lo = std::max(a, eg.s0), hi = std::min(b, eg.s1);
      if (!(hi > lo)) continue;
      const double w2 =
          ((hi - eg.s0) * (hi - eg.s0) - (lo - eg.s0) * (lo - eg.s0)) / (2 * eg.length);
      tr.push_back({e, (hi - lo) - w2, w2});
    }
    ws.transfer_.push_back(std::move(tr));
  }
  ws.stations_ = std::move(st);
  ws.poses_.resize(ws.stations_.size());
  ws.loads_.resize(ws.stations_.size());
  for (std::size_t j = 0; j < ws.stations_.size(); ++j) ws.poses_[j].s = ws.stations_[j].s;
  return ws;
}

AZIMUTH_BEAM_DECL void hodges_beam::require_constrained() const {
  // Rigid motions (t, theta): du = t + theta x x, dc = theta. Each prescribed component at an end
  // is one linear condition on them; fewer than 6 independent ones leave a free rigid motion.
  std::vector<std::array<double, 6>> rows;
  const double len = length();
  for (int end = 0; end < 2; ++end) {
    const auto& nc = sys_.nodes[end == 0 ? 0 : node_count() - 1];
    const vec3 x = sys_.line.node_position[end == 0 ? 0 : node_count() - 1] / len;
    for (int k = 0; k < 6; ++k) {
      if (!nc.prescribed[k]) continue;
      std::array<double, 6> row{};
      if (k < 3) {
        const vec3 t = nc.taxes.col(k);
        const vec3 xt = x.cross(t);  // t . (theta x x) = theta . (x x t)
        for (int q = 0; q < 3; ++q) row[q] = t[q], row[3 + q] = xt[q];
      } else {
        for (int q = 0; q < 3; ++q) row[3 + q] = nc.raxes(q, k - 3);
      }
      rows.push_back(row);
    }
  }
  const int rank = azimuth::detail::beam::rank6(rows);
  if (rank < 6)
    throw parameter_error("root.condition, tip.condition",
                          "the beam is under-constrained: the end conditions leave " +
                              std::to_string(6 - rank) +
                              " of its 6 rigid-body motions free, so a static solution is not "
                              "unique (clamp an end; two pinned ends still leave the rotation "
                              "about the line between them free)");
}

}  // namespace azimuth::blade
