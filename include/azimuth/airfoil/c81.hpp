// Reader and writer of C81 airfoil tables (fixed 7-column format and a free-format variant).
#pragma once

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "azimuth/airfoil/table.hpp"
#include "azimuth/core/error.hpp"
#include "azimuth/core/types.hpp"

namespace azimuth::airfoil {

/// Layout of a C81 file.
enum class c81_format {
  automatic,  ///< fixed when columns 31-42 of line 1 hold six 2-digit integers, else free
  fixed,      ///< the standard 7-column layout (A30,6I2 / 7X,9F7.0 / 10F7.0,(7X,9F7.0))
  free,       ///< whitespace-separated numbers, line breaks insignificant (see read_c81)
};

namespace detail {

inline std::string c81_counts_names(std::size_t k) {
  static const char* const names[6] = {"NML", "NAL", "NMD", "NAD", "NMM", "NAM"};
  return names[k];
}

// The text of a description given as text or as a callable returning it.
template <class What>
std::string describe(const What& what) {
  if constexpr (std::is_invocable_v<const What&>)
    return what();
  else
    return std::string(what);
}

inline std::string columns(std::size_t c0, std::size_t width) {
  return "columns " + std::to_string(c0 + 1) + "-" + std::to_string(c0 + width);
}

// What keeps line 1 from being the fixed header (six right-aligned 2-digit integers in columns
// 31-42 and nothing after them); empty when it is one.
inline std::string c81_fixed_header_problem(std::string_view line) {
  if (line.size() < 42)
    return "the line has " + std::to_string(line.size()) + " columns, the counts end at column 42";
  for (std::size_t k = 0; k < 6; ++k) {
    const std::size_t c0 = 30 + 2 * k;
    const char a = line[c0], b = line[c0 + 1];
    if (!std::isdigit(static_cast<unsigned char>(b)) ||
        (a != ' ' && !std::isdigit(static_cast<unsigned char>(a))))
      return columns(c0, 2) + " hold " + quote(line.substr(c0, 2)) + " where " +
             c81_counts_names(k) + " is expected as a 2-digit integer";
  }
  if (!trim(line.substr(42)).empty())
    return "column 43 onward holds " + quote(line.substr(42)) + " where the line should end";
  return {};
}

// True when line 1 looks like the fixed header.
inline bool c81_fixed_header(std::string_view line) {
  return c81_fixed_header_problem(line).empty();
}

// What keeps line 1 from being the free header (the name, then six non-negative integers);
// empty when it is one, else the counts read so far are unusable.
inline std::string c81_free_header_problem(std::string_view line) {
  const auto t = split_ws(line);
  if (t.size() < 6)
    return "it has " + std::to_string(t.size()) + " blank-separated fields, the counts need 6";
  for (std::size_t k = 0; k < 6; ++k)
    if (!parse_count(t[t.size() - 6 + k]))
      return c81_counts_names(k) + " (field " + std::to_string(t.size() - 6 + k + 1) + ") is " +
             quote(t[t.size() - 6 + k]) + ", not a non-negative integer";
  return {};
}

// Values read alpha row by alpha row (row-major) into the grid's Mach-major layout.
inline std::vector<double> mach_major(const std::vector<double>& rows, std::size_t na,
                                      std::size_t nm) {
  std::vector<double> v(rows.size());
  for (std::size_t i = 0; i < na; ++i)
    for (std::size_t j = 0; j < nm; ++j) v[j * na + i] = rows[i * nm + j];
  return v;
}

// Fixed-column parsing of the numeric rows.
class c81_fixed_parser {
 public:
  explicit c81_fixed_parser(line_reader& in) : in_(in) {}

  coefficient_grid block(std::size_t nm, std::size_t na, const std::string& name) {
    coefficient_grid g;  // filled as the numbers are read: memory follows the file, not the counts
    std::vector<double> rows;
    // Mach row(s): 7 blank columns, then 9 fields of 7 per line.
    while (g.mach.size() < nm) {
      const std::string line = in_.require_line("the " + name + " Mach row");
      require_blank(line, name + " Mach row");
      const std::size_t k = std::min<std::size_t>(9, nm - g.mach.size());
      for (std::size_t f = 0; f < k; ++f) {
        const double m = field(line, 7 + 7 * f,
                               name + " Mach number " + std::to_string(g.mach.size() + 1) + " of " +
                                   std::to_string(nm));
        if (!g.mach.empty() && !(m > g.mach.back()))
          in_.fail(name + " Mach numbers must be strictly increasing: expected more than " +
                   fmt(g.mach.back()) + ", found " + fmt(m) + " in " + columns(7 + 7 * f, 7));
        check_file_mach(in_, m, name + " Mach number in " + columns(7 + 7 * f, 7));
        g.mach.push_back(m);
      }
      require_end(line, 7 + 7 * k, name + " Mach row");
    }
    // One row per alpha: alpha in columns 1-7, then 9 values; continuation lines 7 blanks + 9.
    for (std::size_t i = 0; i < na; ++i) {
      const std::string what_row =
          name + " row " + std::to_string(i + 1) + " of " + std::to_string(na);
      std::string line = in_.require_line(what_row);
      if (i == 0) first_row_line = in_.line();
      const double a = field(line, 0, "alpha [deg] of " + what_row);
      if (!g.alpha.empty() && !(a > g.alpha.back()))
        in_.fail(name + " angles must be strictly increasing: expected more than " +
                 fmt(g.alpha.back()) + " deg, found " + fmt(a) + " deg in columns 1-7");
      check_file_alpha(in_, a, "alpha of " + what_row + " in columns 1-7");
      g.alpha.push_back(a);
      std::size_t j = 0;
      bool first = true;
      while (j < nm) {
        if (!first) {
          line = in_.require_line("a continuation line of " + what_row);
          require_blank(line, "continuation line of " + what_row);
        }
        first = false;
        const std::size_t k = std::min<std::size_t>(9, nm - j);
        for (std::size_t f = 0; f < k; ++f, ++j) {
          const double v = field(line, 7 + 7 * f, [&] {
            return name + " value at alpha " + fmt(a) + " deg, Mach " + fmt(g.mach[j]);
          });
          if (const auto why = implausible_coefficient(name[1], v); !why.empty())
            in_.fail("expected a plausible " + name + " value at alpha " + fmt(a) + " deg, Mach " +
                     fmt(g.mach[j]) + " in " + columns(7 + 7 * f, 7) + ", found " + why);
          rows.push_back(v);
        }
        require_end(line, 7 + 7 * k, what_row);
      }
    }
    for (double& x : g.alpha) x = deg_to_rad(x);
    g.values = mach_major(rows, na, nm);
    return g;
  }

  std::size_t first_row_line = 0;  ///< line of the first alpha row of the last block read

 private:
  line_reader& in_;

  // `what` names the field: text, or a callable returning it (formatted only on failure).
  template <class What>
  double field(const std::string& line, std::size_t c0, const What& what) {
    if (line.size() <= c0)
      in_.fail("expected the " + describe(what) + " in " + columns(c0, 7) +
               ", but the line has only " + std::to_string(line.size()) + " columns");
    const std::string_view f = std::string_view(line).substr(c0, 7);
    if (trim(f).empty())
      in_.fail("expected the " + describe(what) + " in " + columns(c0, 7) + ", found blanks");
    const auto v = parse_double(f);
    if (!v)
      in_.fail("expected the " + describe(what) + " in " + columns(c0, 7) + ", found " + quote(f));
    if (!std::isfinite(*v))
      in_.fail("expected a finite " + describe(what) + " in " + columns(c0, 7) + ", found " +
               quote(f));
    return *v;
  }
  void require_blank(const std::string& line, const std::string& what) {
    if (!trim(std::string_view(line).substr(0, std::min<std::size_t>(7, line.size()))).empty())
      in_.fail("expected columns 1-7 blank at the start of the " + what + ", found " +
               quote(std::string_view(line).substr(0, 7)));
  }
  void require_end(const std::string& line, std::size_t c0, const std::string& what) {
    if (line.size() > c0 && !trim(std::string_view(line).substr(c0)).empty())
      in_.fail("expected the " + what + " to end at column " + std::to_string(c0) +
               " (counts in the header), found more: " + quote(std::string_view(line).substr(c0)));
  }
};

// Free-format parsing: a stream of whitespace-separated numbers.
class c81_free_parser {
 public:
  explicit c81_free_parser(line_reader& in) : in_(in) {}

  // `what` names the number: text, or a callable returning it (formatted only on failure).
  template <class What>
  double number(const What& what) {
    while (pos_ >= toks_.size()) {
      if (!in_.next(line_))
        throw file_error(in_.file(), in_.line() + 1,
                         "unexpected end of file: expected the " + describe(what));
      toks_ = split_ws(line_);
      pos_ = 0;
    }
    const std::string_view t = toks_[pos_++];
    const auto v = parse_double(t);
    if (!v) in_.fail("expected the " + describe(what) + ", found " + quote(t));
    if (!std::isfinite(*v)) in_.fail("expected a finite " + describe(what) + ", found " + quote(t));
    return *v;
  }

  coefficient_grid block(std::size_t nm, std::size_t na, const std::string& name) {
    coefficient_grid g;  // filled as the numbers are read: memory follows the file, not the counts
    std::vector<double> rows;
    for (std::size_t j = 0; j < nm; ++j) {
      const std::string what =
          name + " Mach number " + std::to_string(j + 1) + " of " + std::to_string(nm);
      const double m = number(what);
      if (!g.mach.empty() && !(m > g.mach.back()))
        in_.fail(name + " Mach numbers must be strictly increasing: expected more than " +
                 fmt(g.mach.back()) + ", found " + fmt(m));
      check_file_mach(in_, m, what);
      g.mach.push_back(m);
    }
    for (std::size_t i = 0; i < na; ++i) {
      const std::string what =
          "alpha [deg] of " + name + " row " + std::to_string(i + 1) + " of " + std::to_string(na);
      const double a = number(what);
      if (!g.alpha.empty() && !(a > g.alpha.back()))
        in_.fail(name + " angles must be strictly increasing: expected more than " +
                 fmt(g.alpha.back()) + " deg, found " + fmt(a) + " deg");
      check_file_alpha(in_, a, what);
      if (i == 0) first_row_line = in_.line();
      g.alpha.push_back(a);
      for (std::size_t j = 0; j < nm; ++j) {
        const double v = number(
            [&] { return name + " value at alpha " + fmt(a) + " deg, Mach " + fmt(g.mach[j]); });
        if (const auto why = implausible_coefficient(name[1], v); !why.empty())
          in_.fail("expected a plausible " + name + " value at alpha " + fmt(a) + " deg, Mach " +
                   fmt(g.mach[j]) + ", found " + why);
        rows.push_back(v);
      }
    }
    for (double& x : g.alpha) x = deg_to_rad(x);
    g.values = mach_major(rows, na, nm);
    return g;
  }

  std::size_t first_row_line = 0;  ///< line of the first alpha of the last block read

  // Fails if anything but blanks follows.
  void require_end() {
    if (pos_ < toks_.size())
      in_.fail("expected the end of the file after the CM block, found " + quote(toks_[pos_]));
    while (in_.next(line_))
      if (!trim(line_).empty())
        in_.fail("expected the end of the file after the CM block, found " + quote(line_));
  }

 private:
  line_reader& in_;
  std::string line_;
  std::vector<std::string_view> toks_;
  std::size_t pos_ = 0;
};

inline void c81_check_counts(const line_reader& in, const long (&n)[6]) {
  for (std::size_t k = 0; k < 6; ++k) {
    const long min = (k % 2 == 0) ? 1 : 2;
    if (n[k] < min)
      in.fail("expected " + c81_counts_names(k) + " >= " + std::to_string(min) + " (" +
              (k % 2 == 0 ? "Mach numbers" : "angles") + " of the " +
              (k < 2   ? "CL"
               : k < 4 ? "CD"
                       : "CM") +
              " block), found " + std::to_string(n[k]));
  }
}

}  // namespace detail

/// Reads a C81 airfoil table from a stream; `name` stands for the file in messages.
///
/// Fixed format (the standard): line 1 holds the name in columns 1-30 and six 2-digit integers
/// in columns 31-42: NML NAL NMD NAD NMM NAM, the Mach and alpha counts of the CL, CD and CM
/// blocks. Each block (CL, then CD, then CM) is a Mach row (7 blank columns, then the Mach numbers
/// in 7-column fields, 9 per line, continuation lines again starting with 7 blanks), followed by
/// one row per angle of attack: alpha [deg] in columns 1-7 and the first 9 values in 7-column
/// fields, continuation lines with 7 blank columns and up to 9 more values. Fields may touch
/// ("-0.1234-0.5678"); a field that is blank where a value is expected is an error.
///
/// Free format: line 1 holds the name (any text, possibly empty) followed by the six counts as
/// whitespace-separated integers; then the same numbers in the same order (per block: the Mach
/// numbers, then per alpha the angle and its values) separated by blanks, with line breaks
/// anywhere.
///
/// Automatic detection reads the fixed format when line 1 is a fixed header, else the free
/// format; when neither fits, the error says what each format expects of line 1, and every error
/// of a free reading says why line 1 was not taken for a fixed header.
///
/// The three blocks keep their own grids. Alpha [deg] must lie within +-180 deg, Mach >= 0, both
/// strictly increasing, every number finite, the coefficients within the plausible bounds of
/// table.hpp (|CL| <= max_abs_cl, 0 <= CD <= max_cd, |CM| <= max_abs_cm), a CL angle axis must not
/// look like radians (detail::radians_for_degrees: refused at the first CL row); nothing but
/// blank lines may follow the CM block.
/// Every error throws azimuth::file_error with `name` (the file), the 1-based line (one past the
/// last line for a truncated file) and what was expected versus found. Memory grows with the
/// numbers read, not with the counts of the header.
inline table_data read_c81(std::istream& stream, const std::string& name,
                           c81_format format = c81_format::automatic) {
  detail::line_reader in(stream, name);
  const std::string head = in.require_line("the C81 header (name and six counts)");
  // automatic: the fixed format when line 1 is a fixed header, else the free format; what kept
  // line 1 from being a fixed header is said in every error of the free reading
  std::string not_fixed;
  if (format == c81_format::automatic) {
    not_fixed = detail::c81_fixed_header_problem(head);
    format = not_fixed.empty() ? c81_format::fixed : c81_format::free;
  }
  table_data d;
  long n[6] = {};
  if (format == c81_format::fixed) {
    for (std::size_t k = 0; k < 6; ++k) {
      const std::size_t c0 = 30 + 2 * k;
      const std::string_view f =
          c0 < head.size() ? std::string_view(head).substr(c0, 2) : std::string_view();
      const auto v = detail::parse_count(f);
      if (!v)
        in.fail("expected " + detail::c81_counts_names(k) + " as a 2-digit integer in " +
                detail::columns(c0, 2) + ", found " +
                (detail::trim(f).empty() ? std::string("blanks") : detail::quote(f)));
      n[k] = *v;
    }
    d.name = std::string(detail::trim(std::string_view(head).substr(0, 30)));
  } else {
    const std::string not_free = detail::c81_free_header_problem(head);
    if (!not_free.empty()) {
      if (!not_fixed.empty())  // automatic detection: neither layout fits
        in.fail(
            "expected a C81 header in the fixed format (the name in columns 1-30, then NML "
            "NAL NMD NAD NMM NAM as six 2-digit integers in columns 31-42; here " +
            not_fixed +
            ") or in the free format (the name followed by the six integers separated by "
            "blanks; here " +
            not_free + "), found " + detail::quote(head));
      in.fail("expected the name followed by six integers NML NAL NMD NAD NMM NAM (free format; " +
              not_free + "), found " + detail::quote(head));
    }
    const auto t = detail::split_ws(head);
    for (std::size_t k = 0; k < 6; ++k) n[k] = *detail::parse_count(t[t.size() - 6 + k]);
    if (t.size() > 6) {
      const auto end = t[t.size() - 7].data() + t[t.size() - 7].size();
      d.name = std::string(head.data(), static_cast<std::size_t>(end - head.data()));
      d.name = std::string(detail::trim(d.name));
    }
  }
  try {
    detail::c81_check_counts(in, n);
    const auto u = [&](std::size_t k) { return static_cast<std::size_t>(n[k]); };
    // radians written where the format holds degrees: refused at the first CL row
    const auto check_radians = [&](std::size_t line) {
      if (const auto why = detail::radians_for_degrees(d.cl.alpha, d.cl.mach, d.cl.values);
          !why.empty())
        throw file_error(in.file(), line, why + " (C81 holds degrees)");
    };
    if (format == c81_format::fixed) {
      detail::c81_fixed_parser p(in);
      d.cl = p.block(u(0), u(1), "CL");
      check_radians(p.first_row_line);
      d.cd = p.block(u(2), u(3), "CD");
      d.cm = p.block(u(4), u(5), "CM");
      std::string rest;
      while (in.next(rest))
        if (!detail::trim(rest).empty())
          in.fail("expected the end of the file after the CM block, found " + detail::quote(rest));
    } else {
      detail::c81_free_parser p(in);
      d.cl = p.block(u(0), u(1), "CL");
      check_radians(p.first_row_line);
      d.cd = p.block(u(2), u(3), "CD");
      d.cm = p.block(u(4), u(5), "CM");
      p.require_end();
    }
  } catch (const file_error& e) {
    if (not_fixed.empty()) throw;
    throw file_error(e.file(), e.line(),
                     e.message() +
                         " (read as the free C81 format: line 1 is not a fixed-format "
                         "header, " +
                         not_fixed + ")");
  }
  return d;
}

/// Reads a C81 airfoil table from a file (see the stream overload); file_error with line 0 when
/// the file cannot be opened.
inline table_data read_c81(const std::filesystem::path& path,
                           c81_format format = c81_format::automatic) {
  std::ifstream in = detail::open_for_reading(path);
  return read_c81(in, path.string(), format);
}

/// Formats `v` right-aligned in the 7 columns of a C81 field with as many decimals as fit, at
/// most 4: "%7.4f" for -10 < v < 100 (absolute error <= 5e-5), "%7.3f", "%7.2f"... for larger
/// magnitudes (e.g. alpha -180 -> "-180.00"). Throws parameter_error if |v| needs more than 7
/// digits.
inline std::string c81_field(double v) {
  char buf[64];
  for (int dec = 4; dec >= 0; --dec) {
    const int len = std::snprintf(buf, sizeof buf, "%7.*f", dec, v);
    if (len == 7) {
      std::string s(buf);
      if (s.find_first_of("123456789") == std::string::npos) {  // "-0.0000" -> " 0.0000"
        const auto m = s.find('-');
        if (m != std::string::npos) s[m] = ' ';
      }
      return s;
    }
  }
  throw parameter_error("c81_field.v",
                        "cannot be written in a 7-column C81 field: " + detail::fmt(v));
}

namespace detail {

inline void c81_write_row(std::ofstream& out, const std::string& first,
                          const std::vector<std::string>& fields) {
  out << first;
  for (std::size_t k = 0; k < fields.size(); ++k) {
    if (k > 0 && k % 9 == 0) out << '\n' << "       ";
    out << fields[k];
  }
  out << '\n';
}

// Formats an axis and checks it stays strictly increasing at the written precision.
inline std::vector<std::string> c81_axis(const std::vector<double>& x, const std::string& name) {
  std::vector<std::string> s(x.size());
  double prev = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    s[k] = c81_field(x[k]);
    const double back = *parse_double(s[k]);
    if (k > 0 && !(back > prev))
      throw parameter_error(name, "entries " + std::to_string(k) + " and " + std::to_string(k + 1) +
                                      " (" + fmt(x[k - 1]) + ", " + fmt(x[k]) +
                                      ") are not increasing once written as " + quote(s[k - 1]) +
                                      ", " + quote(s[k]));
    prev = back;
  }
  return s;
}

inline void c81_write_block(std::ofstream& out, const coefficient_grid& g, const std::string& name,
                            double scale) {
  std::vector<double> alpha_deg(g.n_alpha());
  for (std::size_t i = 0; i < g.n_alpha(); ++i) alpha_deg[i] = rad_to_deg(g.alpha[i]);
  const auto ms = c81_axis(g.mach, "table_data." + name + ".mach");
  const auto as = c81_axis(alpha_deg, "table_data." + name + ".alpha");
  c81_write_row(out, "       ", ms);
  std::vector<std::string> row(g.n_mach());
  for (std::size_t i = 0; i < g.n_alpha(); ++i) {
    for (std::size_t j = 0; j < g.n_mach(); ++j) row[j] = c81_field(scale * g(i, j));
    c81_write_row(out, as[i], row);
  }
}

}  // namespace detail

/// Writes `data` as a fixed-format C81 file (see read_c81): the name truncated to 30 columns,
/// counts as 2-digit integers (at most 99 Mach numbers or angles per block, else parameter_error),
/// alpha in degrees; every number written by c81_field (at most 4 decimals in 7 columns:
/// coefficients in (-10, 100) and Mach numbers to 5e-5, alpha to 5e-4 deg within (-10, 100) deg
/// and to 5e-3 deg up to +-180). Throws file_error if the file cannot be written.
inline void write_c81(const table_data& data, const std::filesystem::path& path,
                      double lift_scale = 1.0) {
  data.validate();
  const coefficient_grid* g[3] = {&data.cl, &data.cd, &data.cm};
  const char* names[3] = {"table_data.cl", "table_data.cd", "table_data.cm"};
  for (int b = 0; b < 3; ++b) {
    require(g[b]->n_mach() <= 99, names[b], "C81 allows at most 99 Mach numbers, got ",
            g[b]->n_mach());
    require(g[b]->n_alpha() <= 99, names[b], "C81 allows at most 99 angles, got ", g[b]->n_alpha());
  }
  std::string name = data.name.substr(0, 30);
  std::replace_if(
      name.begin(), name.end(), [](char c) { return c == '\n' || c == '\r'; }, ' ');
  name.resize(30, ' ');
  std::ofstream out(path);
  if (!out) throw file_error(path.string(), 0, "cannot open the file for writing");
  out << name;
  char buf[8];
  for (int b = 0; b < 3; ++b) {
    std::snprintf(buf, sizeof buf, "%2d%2d", static_cast<int>(g[b]->n_mach()),
                  static_cast<int>(g[b]->n_alpha()));
    out << buf;
  }
  out << '\n';
  detail::c81_write_block(out, data.cl, "cl", lift_scale);
  detail::c81_write_block(out, data.cd, "cd", 1.0);
  detail::c81_write_block(out, data.cm, "cm", 1.0);
  out.flush();
  if (!out) throw file_error(path.string(), 0, "write failed");
}

/// Writes the table's data as fixed-format C81 with CL multiplied by the table's lift_scale, so
/// that the file reproduces the coefficients the table returns at its nodes.
inline void write_c81(const table& t, const std::filesystem::path& path) {
  write_c81(t.data(), path, t.lift_scale);
}

}  // namespace azimuth::airfoil
