// Tabulated airfoil: CL, CD, CM on rectangular alpha x Mach grids, bilinear, with extrapolation.
#pragma once

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <istream>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "azimuth/airfoil/concepts.hpp"
#include "azimuth/airfoil/thin_airfoil.hpp"
#include "azimuth/core/error.hpp"
#include "azimuth/core/types.hpp"

namespace azimuth::airfoil {

/// One coefficient tabulated on a rectangular grid of angle of attack x Mach number.
struct coefficient_grid {
  std::vector<double> alpha;   ///< angles of attack [rad] in [-pi, pi], strictly increasing, >= 2
  std::vector<double> mach;    ///< Mach numbers [-], >= 0, strictly increasing, at least 1
  std::vector<double> values;  ///< values[j * alpha.size() + i] at (alpha[i], mach[j])

  /// Number of angles of attack.
  [[nodiscard]] std::size_t n_alpha() const noexcept { return alpha.size(); }
  /// Number of Mach numbers.
  [[nodiscard]] std::size_t n_mach() const noexcept { return mach.size(); }
  /// Value at node (alpha[i], mach[j]).
  [[nodiscard]] double operator()(std::size_t i, std::size_t j) const {
    return values[j * alpha.size() + i];
  }
  /// Value at node (alpha[i], mach[j]).
  double& operator()(std::size_t i, std::size_t j) { return values[j * alpha.size() + i]; }

  /// Throws parameter_error ("<name>.alpha", "<name>.mach", "<name>.values") unless the grid is
  /// well formed: sizes, strictly increasing finite axes, alpha within +-pi (+-180 deg: an axis
  /// beyond is taken for degrees passed where radians are expected), Mach >= 0, finite values.
  void validate(const std::string& name) const {
    const std::string na = name + ".alpha", nm = name + ".mach", nv = name + ".values";
    require(alpha.size() >= 2, na, "needs at least 2 angles of attack, got ", alpha.size());
    require(!mach.empty(), nm, "needs at least 1 Mach number");
    check_axis(alpha, na);
    check_axis(mach, nm);
    constexpr double tol = 1e-9;  // +-180 deg converted to radians may round past pi
    require(alpha.front() >= -pi - tol && alpha.back() <= pi + tol, na,
            "must lie within +-pi (+-180 deg), got ", alpha.front(), " .. ", alpha.back(),
            " rad = ", rad_to_deg(alpha.front()), " .. ", rad_to_deg(alpha.back()),
            " deg: radians expected; did you pass degrees?");
    require(mach.front() >= 0, nm, "must be >= 0, got ", mach.front());
    require(values.size() == alpha.size() * mach.size(), nv, "expected ",
            alpha.size() * mach.size(), " values (", alpha.size(), " alpha x ", mach.size(),
            " Mach), got ", values.size());
    for (std::size_t k = 0; k < values.size(); ++k)
      require(std::isfinite(values[k]), nv, "value ", k, " is not finite: ", values[k]);
  }

 private:
  static void check_axis(const std::vector<double>& x, const std::string& name) {
    for (std::size_t k = 0; k < x.size(); ++k) {
      require(std::isfinite(x[k]), name, "entry ", k, " is not finite: ", x[k]);
      if (k > 0)
        require(x[k] > x[k - 1], name, "must be strictly increasing, entry ", k, " = ", x[k],
                " follows ", x[k - 1]);
    }
  }
};

/// Plausible section coefficients: a table (read from a file or built in code) with a value
/// beyond these bounds is refused (docs/airfoils.md §3). |CL| <= 5 (multi-element high-lift
/// sections reach about 4.5), 0 <= CD <= 3 (a flat plate normal to the flow: 2; drag is never
/// negative), |CM| <= 2 (a flat plate in reverse flow about the quarter chord: about 1).
inline constexpr double max_abs_cl = 5.0;
inline constexpr double max_cd = 3.0;      ///< see max_abs_cl; the lower bound of CD is 0
inline constexpr double max_abs_cm = 2.0;  ///< see max_abs_cl

/// An angle axis read as degrees that spans no more than this [deg] (2 pi: the span of any axis in
/// radians within +-180 deg) while the lift changes faster than `max_lift_slope_per_deg` per
/// degree on average over it is taken for radians written where degrees are expected, and refused.
inline constexpr double radian_axis_span_deg = 2.0 * pi;
/// 0.5 per degree (28.6 per radian): 4.5 times the thin-airfoil slope 2 pi, beyond any attached
/// flow even with Prandtl-Glauert's factor at Mach 0.97; the same table in radians read as degrees
/// shows 57.3 times its slope (about 6 per "degree").
inline constexpr double max_lift_slope_per_deg = 0.5;

namespace detail {

/// Empty when `v` is a plausible value of coefficient `which` ('L', 'D' or 'M' for CL, CD, CM),
/// else why it is not (for the readers' and the table's errors).
inline std::string implausible_coefficient(char which, double v) {
  using azimuth::detail::fmt;
  if (which == 'D') {
    if (v < 0) return "CD = " + fmt(v) + " is negative (drag must be >= 0)";
    if (v > max_cd) return "CD = " + fmt(v) + " is beyond the plausible " + fmt(max_cd);
    return {};
  }
  const double lim = which == 'L' ? max_abs_cl : max_abs_cm;
  if (!(std::abs(v) <= lim))
    return std::string(which == 'L' ? "CL" : "CM") + " = " + fmt(v) +
           " is beyond the plausible range [-" + fmt(lim) + ", " + fmt(lim) + "]";
  return {};
}

/// Empty unless the CL grid looks like an angle axis in radians read as degrees (its alpha axis
/// [rad] spans no more than radian_axis_span_deg degrees while CL changes by more than
/// max_lift_slope_per_deg per degree of it at some Mach number); then the reason, ending in
/// "radians?".
inline std::string radians_for_degrees(const std::vector<double>& alpha,
                                       const std::vector<double>& mach,
                                       const std::vector<double>& cl) {
  using azimuth::detail::fmt;
  const std::size_t na = alpha.size();
  if (na < 2 || cl.size() != na * mach.size()) return {};
  const double span_deg = rad_to_deg(alpha.back() - alpha.front());
  if (!(span_deg <= radian_axis_span_deg * (1 + 1e-9))) return {};
  for (std::size_t j = 0; j < mach.size(); ++j) {
    const auto b = cl.begin() + static_cast<std::ptrdiff_t>(j * na);
    const auto [lo, hi] = std::minmax_element(b, b + static_cast<std::ptrdiff_t>(na));
    const double change = *hi - *lo;
    if (change > max_lift_slope_per_deg * span_deg)
      return "the angles span only " + fmt(rad_to_deg(alpha.front())) + " .. " +
             fmt(rad_to_deg(alpha.back())) + " deg while CL changes by " + fmt(change) +
             " at Mach " + fmt(mach[j]) + " (a lift slope of " + fmt(change / span_deg) +
             " per degree, more than the plausible " + fmt(max_lift_slope_per_deg) +
             "): are the angles in radians? They must be in degrees";
  }
  return {};
}

}  // namespace detail

/// The immutable content of an airfoil table: a name and one grid per coefficient (the grids may
/// differ, as C81 allows).
struct table_data {
  std::string name;     ///< airfoil name (C81: at most 30 characters are written)
  coefficient_grid cl;  ///< lift coefficient
  coefficient_grid cd;  ///< drag coefficient
  coefficient_grid cm;  ///< quarter-chord pitching-moment coefficient, nose up positive

  /// Throws parameter_error naming the first malformed grid member ("table_data.cl.alpha"...):
  /// a malformed grid (coefficient_grid::validate), a value beyond the plausible bounds
  /// (max_abs_cl, max_cd, max_abs_cm; CD >= 0), or a CL grid whose angles look like radians
  /// converted again (detail::radians_for_degrees).
  void validate() const {
    cl.validate("table_data.cl");
    cd.validate("table_data.cd");
    cm.validate("table_data.cm");
    struct named {
      const coefficient_grid* g;
      char which;
      const char* member;
    };
    for (const auto& [g, which, member] :
         {named{&cl, 'L', "table_data.cl.values"}, named{&cd, 'D', "table_data.cd.values"},
          named{&cm, 'M', "table_data.cm.values"}})
      for (std::size_t j = 0; j < g->n_mach(); ++j)
        for (std::size_t i = 0; i < g->n_alpha(); ++i)
          if (const auto why = detail::implausible_coefficient(which, (*g)(i, j)); !why.empty())
            throw parameter_error(member, why + " at alpha " +
                                              azimuth::detail::fmt(rad_to_deg(g->alpha[i])) +
                                              " deg, Mach " + azimuth::detail::fmt(g->mach[j]) +
                                              " of airfoil '" + name + "'");
    if (const auto why = detail::radians_for_degrees(cl.alpha, cl.mach, cl.values); !why.empty())
      throw parameter_error("table_data.cl.alpha", why + " (airfoil '" + name + "')");
  }
};

/// Builds table_data with one grid shared by CL, CD and CM. `alpha` [rad] within +-pi (an axis
/// beyond, degrees passed for radians, is a parameter_error saying so), `mach` [-] >= 0; each
/// value vector is Mach-major: v[j * alpha.size() + i]. Throws parameter_error naming the member.
inline table_data make_table_data(std::string name, const std::vector<double>& alpha,
                                  const std::vector<double>& mach, std::vector<double> cl,
                                  std::vector<double> cd, std::vector<double> cm) {
  table_data d;
  d.name = std::move(name);
  d.cl = {alpha, mach, std::move(cl)};
  d.cd = {alpha, mach, std::move(cd)};
  d.cm = {alpha, mach, std::move(cm)};
  d.validate();
  return d;
}

/// What a table does for an angle of attack outside its alpha range.
enum class extrapolation_mode {
  error,    ///< throw parameter_error naming alpha and the range
  viterna,  ///< Viterna-Corrigan to +-90 deg, the airfoil seen backwards beyond (post_stall)
};

namespace detail {

/// O(1) cell lookup on a strictly increasing axis: a bucket array at (at most) the smallest node
/// spacing gives a starting cell, corrected by at most a step or two.
class axis_locator {
 public:
  axis_locator() = default;
  explicit axis_locator(const std::vector<double>& x) {
    const std::size_t n = x.size();
    if (n < 2) return;
    double h = std::numeric_limits<double>::infinity();
    for (std::size_t k = 1; k < n; ++k) h = std::min(h, x[k] - x[k - 1]);
    const double range = x[n - 1] - x[0];
    constexpr double max_buckets = 4096;
    h = std::max(h, range / max_buckets);
    x0_ = x[0];
    inv_h_ = 1.0 / h;
    double buckets = range * inv_h_;
    if (!(buckets <= max_buckets)) {  // subnormal spacing: 1 / h overflows; one bucket, linear walk
      inv_h_ = 0;
      buckets = 0;
    }
    const auto nb = static_cast<std::size_t>(buckets) + 1;
    bucket_.resize(nb);
    std::size_t i = 0;
    for (std::size_t k = 0; k < nb; ++k) {
      const double xk = x0_ + static_cast<double>(k) * h;
      while (i + 2 < n && x[i + 1] <= xk) ++i;
      bucket_[k] = static_cast<std::uint32_t>(i);
    }
  }

  /// Cell i in [0, n-2] with x[i] <= v <= x[i+1], for v in [x.front(), x.back()] (finite).
  [[nodiscard]] std::size_t cell(const double* x, std::size_t n, double v) const noexcept {
    const double s = (v - x0_) * inv_h_;
    std::size_t k = s > 0 ? static_cast<std::size_t>(s) : 0;
    if (k >= bucket_.size()) k = bucket_.size() - 1;
    std::size_t i = bucket_[k];
    while (i > 0 && v < x[i]) --i;
    while (i + 2 < n && v >= x[i + 1]) ++i;
    return i;
  }

 private:
  double x0_ = 0, inv_h_ = 0;
  std::vector<std::uint32_t> bucket_;
};

/// A coefficient grid with its lookup accelerators and range facts.
struct prepared_grid {
  coefficient_grid g;
  axis_locator alpha_loc, mach_loc;
  double lo = 0, hi = 0;     // alpha range [rad]
  bool full_circle = false;  // covers [-pi, pi] up to round-off

  prepared_grid() = default;
  explicit prepared_grid(coefficient_grid grid) : g(std::move(grid)) {
    alpha_loc = axis_locator(g.alpha);
    mach_loc = axis_locator(g.mach);
    lo = g.alpha.front();
    hi = g.alpha.back();
    constexpr double tol = 1e-6;
    full_circle = lo <= -pi + tol && hi >= pi - tol;
  }

  [[nodiscard]] bool contains(double a) const noexcept {
    return full_circle || (a >= lo && a <= hi);
  }

  // Mach cell and weight, Mach clamped to the grid range.
  void mach_cell(double m, std::size_t& j, double& u) const noexcept {
    const std::size_t nm = g.mach.size();
    if (nm == 1 || m <= g.mach.front()) {
      j = 0;
      u = 0;
      return;
    }
    if (m >= g.mach.back()) {
      j = nm - 2;
      u = 1;
      return;
    }
    j = mach_loc.cell(g.mach.data(), nm, m);
    u = (m - g.mach[j]) / (g.mach[j + 1] - g.mach[j]);
  }

  // Bilinear value; a is clamped to [lo, hi], m to the Mach range. Exact at nodes.
  [[nodiscard]] double interp(double a, double m) const noexcept {
    a = std::clamp(a, lo, hi);
    const std::size_t na = g.alpha.size();
    const double* x = g.alpha.data();
    const std::size_t i = alpha_loc.cell(x, na, a);
    const double t = (a - x[i]) / (x[i + 1] - x[i]);
    std::size_t j;
    double u;
    mach_cell(m, j, u);
    const double* v = g.values.data() + j * na + i;
    const double c0 = (1.0 - t) * v[0] + t * v[1];
    if (u == 0) return c0;
    const double c1 = (1.0 - t) * v[na] + t * v[na + 1];
    return (1.0 - u) * c0 + u * c1;
  }

  // Value at the first (upper = false) or last alpha node, interpolated in Mach.
  [[nodiscard]] double edge(bool upper, double m) const noexcept {
    const std::size_t na = g.alpha.size(), i = upper ? na - 1 : 0;
    std::size_t j;
    double u;
    mach_cell(m, j, u);
    const double c0 = g.values[j * na + i];
    if (u == 0) return c0;
    return (1.0 - u) * c0 + u * g.values[(j + 1) * na + i];
  }
};

struct table_storage {
  std::string name;
  prepared_grid cl, cd, cm;
};

}  // namespace detail

/// Tabulated airfoil policy: bilinear interpolation in alpha and Mach of table_data, exact at the
/// nodes (including the first and last breakpoints), Mach clamped to each grid's range, and a
/// chosen behaviour outside the alpha range (`extrapolation`). The data are immutable and shared
/// between copies; the policy members are plain data. Evaluation allocates nothing and finds the
/// cell in O(1).
///
/// Outside a grid's alpha range with extrapolation_mode::viterna, each coefficient is continued
/// by the post_stall model matched at that grid's last breakpoint at each end (CL, CD: Viterna-
/// Corrigan with the breakpoint values at the query Mach; CM: blend to the flat plate), and the
/// reverse half |alpha| > 90 deg is the airfoil seen backwards (mirror angle, lift times
/// `reverse_lift_factor`). This needs -90 < alpha_first < 0 < alpha_last < 90 deg, or a grid that
/// covers the full circle -180..180 deg (then no extrapolation ever happens).
class table {
 public:
  extrapolation_mode extrapolation = extrapolation_mode::viterna;  ///< outside the alpha range
  double lift_scale = 1.0;           ///< multiplies tabulated CL (Harris's .cld is pre-scaled)
  double cd_max = 2.0;               ///< Viterna B1 = CD at 90 deg (see viterna_cd_max(AR))
  double reverse_lift_factor = 1.0;  ///< k, lift of the airfoil seen backwards

  /// Takes the data (validated: parameter_error on malformed grids) and the policy.
  explicit table(table_data data, extrapolation_mode mode = extrapolation_mode::viterna,
                 double scale = 1.0)
      : extrapolation(mode), lift_scale(scale) {
    data.validate();
    auto s = std::make_shared<detail::table_storage>();
    s->name = std::move(data.name);
    s->cl = detail::prepared_grid(std::move(data.cl));
    s->cd = detail::prepared_grid(std::move(data.cd));
    s->cm = detail::prepared_grid(std::move(data.cm));
    store_ = std::move(s);
    validate();
  }

  /// Throws parameter_error naming the first invalid policy member.
  void validate() const {
    require_positive(lift_scale, "table.lift_scale");
    require_positive(cd_max, "table.cd_max");
    require_non_negative(reverse_lift_factor, "table.reverse_lift_factor");
    if (extrapolation == extrapolation_mode::viterna) {
      check_viterna_range(store_->cl, "cl");
      check_viterna_range(store_->cd, "cd");
      check_viterna_range(store_->cm, "cm");
    }
  }

  /// Airfoil name.
  [[nodiscard]] const std::string& name() const noexcept { return store_->name; }
  /// The tabulated CL grid (unscaled), CD grid and CM grid.
  [[nodiscard]] const coefficient_grid& cl_grid() const noexcept { return store_->cl.g; }
  [[nodiscard]] const coefficient_grid& cd_grid() const noexcept { return store_->cd.g; }
  [[nodiscard]] const coefficient_grid& cm_grid() const noexcept { return store_->cm.g; }
  /// The Mach numbers every coefficient is tabulated for: the intersection of the ranges of the
  /// grids with more than one Mach number (a grid with one Mach number is Mach-independent and
  /// does not limit it; [0, inf) when no grid has two). Beyond it the table clamps. Empty
  /// (min > max) when the grids' ranges do not overlap.
  [[nodiscard]] mach_interval mach_range() const noexcept {
    mach_interval r{0.0, std::numeric_limits<double>::infinity()};
    bool any = false;
    for (const detail::prepared_grid* g : {&store_->cl, &store_->cd, &store_->cm}) {
      if (g->g.mach.size() < 2) continue;
      r.min = any ? std::max(r.min, g->g.mach.front()) : g->g.mach.front();
      r.max = any ? std::min(r.max, g->g.mach.back()) : g->g.mach.back();
      any = true;
    }
    return r;
  }
  /// A copy of the data (unscaled CL).
  [[nodiscard]] table_data data() const {
    return {store_->name, store_->cl.g, store_->cd.g, store_->cm.g};
  }

  /// Section coefficients at angle of attack `alpha` [rad] (any value; wrapped into [-pi, pi))
  /// and Mach number `mach` [-]. NaN in, NaN out. Throws parameter_error outside the alpha range
  /// when extrapolation == extrapolation_mode::error.
  [[nodiscard]] airfoil::coefficients coefficients(double alpha, double mach) const {
    if (std::isnan(alpha) || std::isnan(mach)) {
      const double nan = std::numeric_limits<double>::quiet_NaN();
      return {nan, nan, nan};
    }
    if (alpha < -pi || alpha >= pi) alpha = wrap_pi(alpha);
    const detail::table_storage& s = *store_;
    const double cl =
        s.cl.contains(alpha) ? lift_scale * s.cl.interp(alpha, mach) : cl_outside(alpha, mach);
    const double cd = s.cd.contains(alpha) ? s.cd.interp(alpha, mach) : cd_outside(alpha, mach);
    const double cm =
        s.cm.contains(alpha) ? s.cm.interp(alpha, mach) : cm_outside(alpha, mach, cl, cd);
    return {cl, cd, cm};
  }

 private:
  std::shared_ptr<const detail::table_storage> store_;

  static void check_viterna_range(const detail::prepared_grid& g, const char* name) {
    if (g.full_circle) return;
    require(g.lo > -0.5 * pi && g.lo < 0 && g.hi > 0 && g.hi < 0.5 * pi, "table.extrapolation",
            "viterna needs the ", name, " alpha range inside (-90, 0) .. (0, 90) ",
            "deg or covering -180..180 deg, got ", rad_to_deg(g.lo), " .. ", rad_to_deg(g.hi),
            " deg; use extrapolation_mode::error");
  }

  [[noreturn]] void out_of_range(const detail::prepared_grid& g, const char* name,
                                 double alpha) const {
    throw parameter_error("table.coefficients.alpha",
                          "alpha = " + detail::fmt(rad_to_deg(alpha)) + " deg is outside the " +
                              name + " table range [" + detail::fmt(rad_to_deg(g.lo)) + ", " +
                              detail::fmt(rad_to_deg(g.hi)) + "] deg of airfoil '" + store_->name +
                              "' (extrapolation = error)");
  }

  // CL for |a| <= pi/2: table inside, Viterna outside.
  double cl_forward(double a, double m) const {
    const detail::prepared_grid& g = store_->cl;
    if (g.contains(a)) return lift_scale * g.interp(a, m);
    const bool up = a > g.hi;
    return post_stall::viterna_cl(a, up ? g.hi : g.lo, lift_scale * g.edge(up, m), cd_max);
  }
  double cd_forward(double a, double m) const {
    const detail::prepared_grid& g = store_->cd;
    if (g.contains(a)) return g.interp(a, m);
    const bool up = a > g.hi;
    return post_stall::viterna_cd(a, up ? g.hi : g.lo, g.edge(up, m), cd_max);
  }
  double cl_outside(double a, double m) const {
    if (extrapolation == extrapolation_mode::error) out_of_range(store_->cl, "CL", a);
    if (std::abs(a) <= 0.5 * pi) return cl_forward(a, m);
    return -reverse_lift_factor * cl_forward(post_stall::mirror(a), m);
  }
  double cd_outside(double a, double m) const {
    if (extrapolation == extrapolation_mode::error) out_of_range(store_->cd, "CD", a);
    if (std::abs(a) <= 0.5 * pi) return cd_forward(a, m);
    return cd_forward(post_stall::mirror(a), m);
  }
  double cm_outside(double a, double m, double cl, double cd) const {
    const detail::prepared_grid& g = store_->cm;
    if (extrapolation == extrapolation_mode::error) out_of_range(g, "CM", a);
    const double cn = post_stall::normal_force(a, cl, cd);
    if (std::abs(a) > 0.5 * pi) return post_stall::reverse_cm(a, cn);
    const bool up = a > g.hi;
    return post_stall::blend_cm(a, up ? g.hi : g.lo, g.edge(up, m), cn);
  }
};

static_assert(airfoil_model<table> && mach_ranged_airfoil<table>);

namespace detail {

/// Opens a file for reading, or throws file_error (line 0).
inline std::ifstream open_for_reading(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw file_error(path.string(), 0, "cannot open the file for reading");
  return in;
}

/// Reads a text stream line by line, counting 1-based lines, stripping a trailing '\r'; `name`
/// stands for the file in messages.
class line_reader {
 public:
  line_reader(std::istream& in, std::string name) : file_(std::move(name)), in_(&in) {}
  /// Next line into `line`; false at end of file.
  bool next(std::string& line) {
    if (!std::getline(*in_, line)) return false;
    ++line_;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
  }
  /// Next line or a file_error "unexpected end of file: expected <what>".
  std::string require_line(const std::string& what) {
    std::string s;
    if (!next(s)) throw file_error(file_, line_ + 1, "unexpected end of file: expected " + what);
    return s;
  }
  [[nodiscard]] std::size_t line() const noexcept { return line_; }
  [[nodiscard]] const std::string& file() const noexcept { return file_; }
  /// Throws file_error at the current line.
  [[noreturn]] void fail(const std::string& what) const { throw file_error(file_, line_, what); }

 private:
  std::string file_;
  std::istream* in_;
  std::size_t line_ = 0;
};

/// Fails at the reader's line unless an angle of attack read from a file [deg] lies within
/// +-180 deg (the table files hold degrees).
inline void check_file_alpha(const line_reader& in, double a, const std::string& what) {
  if (!(std::abs(a) <= 180.0))
    in.fail("expected the " + what +
            " within +-180 deg (the file's angles are in degrees), found " +
            azimuth::detail::fmt(a));
}
/// Fails at the reader's line unless a Mach number read from a file is >= 0.
inline void check_file_mach(const line_reader& in, double m, const std::string& what) {
  if (!(m >= 0)) in.fail("expected the " + what + " >= 0, found " + azimuth::detail::fmt(m));
}

/// Whitespace-separated tokens of a line.
inline std::vector<std::string_view> split_ws(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
    const std::size_t b = i;
    while (i < s.size() && s[i] != ' ' && s[i] != '\t') ++i;
    if (i > b) out.push_back(s.substr(b, i - b));
  }
  return out;
}

/// s without leading and trailing blanks.
inline std::string_view trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

/// Parses a whole token as a double (accepts a leading '+' and Fortran 'D' exponents); empty when
/// it is not a number. NaN and infinities parse (the caller rejects them with a clear message).
inline std::optional<double> parse_double(std::string_view tok) {
  tok = trim(tok);
  if (!tok.empty() && tok.front() == '+') tok.remove_prefix(1);
  if (tok.empty()) return std::nullopt;
  std::string buf(tok);
  for (char& c : buf)
    if (c == 'D' || c == 'd') c = 'e';
  double v = 0;
  const auto [p, ec] = std::from_chars(buf.data(), buf.data() + buf.size(), v);
  if (ec != std::errc() || p != buf.data() + buf.size()) return std::nullopt;
  return v;
}

/// Parses a whole token as a non-negative integer; empty when it is not one.
inline std::optional<long> parse_count(std::string_view tok) {
  tok = trim(tok);
  if (tok.empty()) return std::nullopt;
  long v = 0;
  const auto [p, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
  if (ec != std::errc() || p != tok.data() + tok.size() || v < 0) return std::nullopt;
  return v;
}

/// Quotes a (possibly long) piece of input for an error message.
inline std::string quote(std::string_view s) {
  constexpr std::size_t max = 60;
  std::string q;  // appended piece by piece (GCC 12 warns falsely on "'" + std::string(...))
  q.reserve(std::min(s.size(), max) + 5);
  q += '\'';
  q.append(s.substr(0, max));
  q += s.size() > max ? "...'" : "'";
  return q;
}

}  // namespace detail

}  // namespace azimuth::airfoil
