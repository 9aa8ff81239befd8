// Reader of SMARTROTOR .cld airfoil tables (CL, CD, CM per angle, in Mach blocks).
#pragma once

#include <cmath>
#include <filesystem>
#include <fstream>
#include <istream>
#include <string>
#include <string_view>
#include <vector>

#include "azimuth/airfoil/table.hpp"
#include "azimuth/core/error.hpp"
#include "azimuth/core/types.hpp"

namespace azimuth::airfoil {

namespace detail {

// Reads `count` finite numbers starting on the next line, possibly over several lines; `what`
// names them in messages. Every number must be finite; fails on a non-number.
inline std::vector<double> read_number_list(line_reader& in, std::size_t count,
                                            const std::string& what) {
  std::vector<double> out;  // grows with the numbers read, not with the count of the header
  while (out.size() < count) {
    const std::string line = in.require_line(std::to_string(count) + " " + what);
    const auto toks = split_ws(line);
    if (toks.empty())
      in.fail("expected " + std::to_string(count) + " " + what + ", found a blank line");
    for (auto t : toks) {
      const auto v = parse_double(t);
      if (!v)
        in.fail("expected " + std::to_string(count) + " " + what + ", found " + quote(t) +
                " after " + std::to_string(out.size()) + " of them");
      if (!std::isfinite(*v))
        in.fail("expected a finite number in the " + what + ", found " + quote(t));
      if (out.size() == count)
        in.fail("expected " + std::to_string(count) + " " + what + ", found more (" + quote(t) +
                ")");
      out.push_back(*v);
    }
  }
  return out;
}

// Fails unless x is strictly increasing (x read at the reader's current line).
inline void require_increasing(const line_reader& in, const std::vector<double>& x,
                               const std::string& what) {
  for (std::size_t k = 1; k < x.size(); ++k)
    if (!(x[k] > x[k - 1]))
      in.fail(what + " must be strictly increasing: entry " + std::to_string(k + 1) + " = " +
              fmt(x[k]) + " follows " + fmt(x[k - 1]));
}

}  // namespace detail

/// Reads a SMARTROTOR .cld table (e.g. data/23573.cld):
///
///     line 1   title (becomes the name)
///     line 2   label "NPSPAN NPANGL"
///     line 3   NPSPAN NPANGL: the number of Mach numbers and of angles
///     line 4   comment
///     ...      NPSPAN Mach numbers, strictly increasing (may continue over several lines)
///     next     comment
///     ...      NPANGL angles of attack [deg], strictly increasing (may continue over lines)
///     then, per Mach number: a line "For Mach <M>" (<M> optional; when present it must equal
///              the Mach list entry), then NPANGL lines of "CL CD CM".
///
/// Blank lines after the last block are allowed, anything else there is an error. All three
/// coefficients share one grid; angles are converted to radians. CL is returned as written
/// (Harris's table is already scaled to his lift slope, so table{read_cld(p)} needs no
/// lift_scale). Angles must lie within +-180 deg, Mach numbers be >= 0, coefficients within the
/// plausible bounds of table.hpp (|CL| <= max_abs_cl, 0 <= CD <= max_cd, |CM| <= max_abs_cm), and
/// an angle axis that looks like radians (detail::radians_for_degrees) is refused at the line of
/// the angles. Every error throws
/// azimuth::file_error with `name` (the file), the 1-based line and what was expected versus
/// found. Memory grows with the numbers read, not with the counts of line 3.
inline table_data read_cld(std::istream& stream, const std::string& name) {
  detail::line_reader in(stream, name);
  table_data d;
  d.name = std::string(detail::trim(in.require_line("a title line")));
  in.require_line("the label line 'NPSPAN NPANGL'");
  const std::string counts = in.require_line("the counts 'NPSPAN NPANGL'");
  const auto ct = detail::split_ws(counts);
  if (ct.size() != 2)
    in.fail("expected two counts 'NPSPAN NPANGL', found " + std::to_string(ct.size()) +
            " fields in " + detail::quote(counts));
  const auto nm = detail::parse_count(ct[0]), na = detail::parse_count(ct[1]);
  if (!nm || *nm < 1)
    in.fail("expected NPSPAN >= 1 (number of Mach numbers), found " + detail::quote(ct[0]));
  if (!na || *na < 2)
    in.fail("expected NPANGL >= 2 (number of angles), found " + detail::quote(ct[1]));
  const auto n_mach = static_cast<std::size_t>(*nm), n_alpha = static_cast<std::size_t>(*na);

  in.require_line("the comment line before the Mach numbers");
  std::vector<double> mach = detail::read_number_list(in, n_mach, "Mach numbers");
  detail::require_increasing(in, mach, "the Mach numbers");
  for (double m : mach) detail::check_file_mach(in, m, "Mach numbers");
  in.require_line("the comment line before the angles");
  std::vector<double> alpha_deg = detail::read_number_list(in, n_alpha, "angles [deg]");
  const std::size_t angles_line = in.line();
  detail::require_increasing(in, alpha_deg, "the angles");
  detail::check_file_alpha(in, alpha_deg.front(), "angles");
  detail::check_file_alpha(in, alpha_deg.back(), "angles");

  std::vector<double> alpha(n_alpha);
  for (std::size_t i = 0; i < n_alpha; ++i) alpha[i] = deg_to_rad(alpha_deg[i]);
  std::vector<double> cl, cd, cm;  // in reading order, which is the Mach-major layout

  for (std::size_t j = 0; j < n_mach; ++j) {
    const std::string head = in.require_line("'For Mach " + detail::fmt(mach[j]) + "'");
    const auto ht = detail::split_ws(head);
    if (ht.size() < 2 || ht[0] != "For" || ht[1] != "Mach" || ht.size() > 3)
      in.fail("expected 'For Mach " + detail::fmt(mach[j]) + "' (block " + std::to_string(j + 1) +
              " of " + std::to_string(n_mach) + "), found " + detail::quote(head));
    if (ht.size() == 3) {
      const auto m = detail::parse_double(ht[2]);
      if (!m || !(std::abs(*m - mach[j]) <= 1e-9 * std::max(1.0, std::abs(mach[j]))))
        in.fail("expected 'For Mach " + detail::fmt(mach[j]) + "' (Mach list entry " +
                std::to_string(j + 1) + "), found " + detail::quote(head));
    }
    for (std::size_t i = 0; i < n_alpha; ++i) {
      // formatted only for a message
      const auto what = [&] {
        return "'CL CD CM' at Mach " + detail::fmt(mach[j]) + ", alpha " +
               detail::fmt(alpha_deg[i]) + " deg";
      };
      std::string line;
      if (!in.next(line))
        throw file_error(in.file(), in.line() + 1, "unexpected end of file: expected " + what());
      const auto t = detail::split_ws(line);
      if (t.size() != 3)
        in.fail("expected 3 numbers " + what() + ", found " + std::to_string(t.size()) +
                " fields in " + detail::quote(line));
      double v[3];
      for (int k = 0; k < 3; ++k) {
        const auto x = detail::parse_double(t[k]);
        if (!x)
          in.fail("expected 3 numbers " + what() + ", found " + detail::quote(t[k]) + " in " +
                  detail::quote(line));
        if (!std::isfinite(*x))
          in.fail("expected a finite number " + what() + ", found " + detail::quote(t[k]));
        v[k] = *x;
      }
      for (int k = 0; k < 3; ++k)
        if (const auto why = detail::implausible_coefficient("LDM"[k], v[k]); !why.empty())
          in.fail("expected plausible " + what() + ", found " + why);
      cl.push_back(v[0]);
      cd.push_back(v[1]);
      cm.push_back(v[2]);
    }
  }
  std::string rest;
  while (in.next(rest))
    if (!detail::trim(rest).empty())
      in.fail("expected the end of the file after " + std::to_string(n_mach) + " Mach blocks of " +
              std::to_string(n_alpha) + " lines, found " + detail::quote(rest));

  if (const auto why = detail::radians_for_degrees(alpha, mach, cl); !why.empty())
    throw file_error(in.file(), angles_line, why + " (the .cld format holds degrees)");
  d.cl = {alpha, mach, std::move(cl)};
  d.cd = {alpha, mach, std::move(cd)};
  d.cm = {std::move(alpha), std::move(mach), std::move(cm)};
  return d;
}

/// Reads a SMARTROTOR .cld table from a file (see the stream overload); file_error with line 0
/// when the file cannot be opened.
inline table_data read_cld(const std::filesystem::path& path) {
  std::ifstream in = detail::open_for_reading(path);
  return read_cld(in, path.string());
}

}  // namespace azimuth::airfoil
