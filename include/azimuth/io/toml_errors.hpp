// TOML input (toml++) with one clear error per mistake: file, line and key; command-line
// overrides (--set KEY=VALUE) parsed as TOML values and named in their errors.
#pragma once

#if __has_include(<toml++/toml.hpp>)
#include <toml++/toml.hpp>  // toml++ >= 3.4
#elif __has_include(<toml++/toml.h>)
#include <toml++/toml.h>  // toml++ 3.3 (Debian 12)
#else
#error \
    "azimuth/io/toml_errors.hpp needs toml++ (Debian libtomlplusplus-dev): link tomlplusplus::tomlplusplus"
#endif

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "azimuth/core/error.hpp"

namespace azimuth::io {

namespace detail {

/// Finds the table headers (`[` or `[[` opening a statement at the top level: not inside a value,
/// a string or a comment) whose first non-blank character cannot start a key. toml++ 3.3 (Debian
/// 12) does not reject those itself: it enters its key parser with a broken precondition (an
/// assertion in debug builds, undefined behaviour with NDEBUG; `[\r`, `[=`, `[[[`, `[#`;
/// marzer/tomlplusplus pull request 301 fixed part of it upstream), found by fuzz/rotor_case.cpp.
/// Returns the 1-based line of the first such header, 0 if there is none.
inline std::size_t bad_table_header_line(std::string_view text) {
  const auto key_start = [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-' || c == '"' || c == '\'';
  };
  std::size_t line = 1, i = 0, depth = 0;  // depth: open [ and { of a value
  bool statement_start = true;             // only blanks since the last newline, at top level
  const std::size_t n = text.size();
  const auto starts = [&](std::size_t at, std::string_view w) {
    return text.substr(at, w.size()) == w;
  };
  while (i < n) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      ++i;
      statement_start = depth == 0;
      continue;
    }
    if (c == ' ' || c == '\t') {
      ++i;
      continue;
    }
    if (c == '#') {  // comment to the end of the line
      while (i < n && text[i] != '\n') ++i;
      continue;
    }
    if (statement_start && c == '[') {
      std::size_t j = i + 1;
      if (j < n && text[j] == '[') ++j;
      while (j < n && (text[j] == ' ' || text[j] == '\t')) ++j;
      if (j >= n || !key_start(text[j])) return line;
      statement_start = false;
      i = j;
      continue;
    }
    statement_start = false;
    if (starts(i, "\"\"\"") || starts(i, "\'\'\'")) {  // multi-line string
      const std::string_view close = text.substr(i, 3);
      i += 3;
      while (i < n && !starts(i, close)) {
        if (text[i] == '\n') ++line;
        if (close[0] == '"' && text[i] == '\\') ++i;
        ++i;
      }
      i += 3;
      while (i < n && text[i] == close[0]) ++i;  // up to two quotes may end the content
      continue;
    }
    if (c == '"' || c == '\'') {  // one-line string (a newline ends it: toml++ reports that)
      ++i;
      while (i < n && text[i] != c && text[i] != '\n') {
        if (c == '"' && text[i] == '\\') ++i;
        ++i;
      }
      if (i < n && text[i] == c) ++i;
      continue;
    }
    if (c == '[' || c == '{') ++depth;
    if ((c == ']' || c == '}') && depth > 0) --depth;
    ++i;
  }
  return 0;
}

}  // namespace detail

/// "a string", "an integer", ... for messages.
inline std::string_view toml_type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a floating-point number";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::table:
      return "a table";
    case toml::node_type::date:
    case toml::node_type::time:
    case toml::node_type::date_time:
      return "a date or time";
    case toml::node_type::none:
      break;
  }
  return "nothing";
}

/// A parsed TOML document, where its values came from (the file, or a command-line override),
/// and the errors that name them.
class toml_document {
 public:
  /// Parses `path`. Throws file_error(path, 0) when it cannot be read and file_error(path, line)
  /// with toml++'s description on a syntax error.
  static toml_document parse_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw file_error(path, 0, "cannot read the file");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad()) throw file_error(path, 0, "cannot read the file");
    return parse(text, path);
  }

  /// Parses TOML `text`; `path` names it in messages (file_error(path, line) on a syntax error).
  static toml_document parse(std::string_view text, const std::string& path) {
    toml_document d;
    d.path_ = path;
    if (const auto line = detail::bad_table_header_line(text))
      throw file_error(path, line,
                       "TOML syntax error: a table header must start with a key (letters, "
                       "digits, _ or -, or a quoted key)");
    try {
      d.root_ = toml::parse(text, path);
    } catch (const toml::parse_error& e) {
      const auto line = static_cast<std::size_t>(e.source().begin.line);
      const std::string what(e.description());
      if (line == 0 && !e.source().begin) throw file_error(path, 0, "cannot read: " + what);
      throw file_error(path, line, "TOML syntax error: " + what);
    }
    return d;
  }

  /// Applies an override "KEY=VALUE": KEY is a dotted key (tables are created as needed), VALUE
  /// a TOML value (`9`, `0.12`, `true`, `"drees"`, `[[0.2, 0.1], [1.0, 0.08]]`); a bare word that
  /// is not TOML (`drees`, as left by a shell that ate the quotes) is taken as a string. An empty
  /// VALUE ("KEY=") removes the key (so that `--set operating.rpm= --set operating.omega=40`
  /// works on a case that gives rpm). Throws parameter_error("--set KEY=VALUE", why) when
  /// malformed or when KEY crosses a non-table.
  void set(std::string_view assignment) {
    const std::string text(assignment);
    const std::string name = "--set " + text;
    const auto eq = assignment.find('=');
    if (eq == std::string_view::npos)
      throw parameter_error(name, "expected KEY=VALUE, e.g. controls.collective_deg=9");
    const std::string key = trim(assignment.substr(0, eq));
    const std::string value = trim(assignment.substr(eq + 1));
    std::vector<std::string> parts;
    std::size_t start = 0;
    for (;;) {
      const auto dot = key.find('.', start);
      parts.push_back(
          key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
      if (dot == std::string::npos) break;
      start = dot + 1;
    }
    for (const auto& p : parts)
      if (p.empty() || p.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                           "0123456789_-") != std::string::npos)
        throw parameter_error(name,
                              "the key must be dotted bare keys (letters, digits, _ and -), "
                              "e.g. operating.advance_ratio; got '" +
                                  key + "'");
    if (value.empty()) {  // unset
      toml::table* t = &root_;
      for (std::size_t i = 0; t && i + 1 < parts.size(); ++i) {
        toml::node* n = t->get(parts[i]);
        t = n ? n->as_table() : nullptr;
      }
      if (!t || !t->get(parts.back()))
        throw parameter_error(name, "'" + key + "' is not in the case: nothing to unset");
      t->erase(parts.back());
      overrides_[key] = text;
      return;
    }
    toml::table parsed;
    if (detail::bad_table_header_line("v = " + value) != 0)
      throw parameter_error(name, "the value is not a TOML value (a table header inside it)");
    try {
      parsed = toml::parse("v = " + value, name);
    } catch (const toml::parse_error& e) {
      if (!bare_word(value))
        throw parameter_error(name,
                              "the value is not a TOML value: " + std::string(e.description()));
      parsed.insert_or_assign("v", value);
    }
    toml::table* t = &root_;
    std::string so_far;
    for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
      so_far += (i ? "." : "") + parts[i];
      toml::node* n = t->get(parts[i]);
      if (!n) {  // a table the file lacks: created by this override (errors in it name it)
        t->insert_or_assign(parts[i], toml::table{});
        n = t->get(parts[i]);
        overrides_.emplace(so_far, text);
      }
      if (!n->is_table())
        throw parameter_error(
            name, "'" + so_far + "' is " + std::string(toml_type_name(*n)) + ", not a table");
      t = n->as_table();
    }
    t->insert_or_assign(parts.back(), std::move(*parsed.get("v")));
    overrides_[key] = text;
  }

  const std::string& path() const noexcept { return path_; }
  const toml::table& root() const noexcept { return root_; }

  /// The override that set `key` (dotted), or empty.
  std::optional<std::string> override_of(std::string_view key) const {
    const auto it = overrides_.find(std::string(key));
    if (it == overrides_.end()) return std::nullopt;
    return it->second;
  }

  /// Throws the error about `key` (dotted, e.g. "rotor.radius"), found at line `line` of the file:
  /// file_error(path, line, "<key>: <why>"), or parameter_error("--set KEY=VALUE", why) when the
  /// key (or a table above it) was set on the command line.
  [[noreturn]] void fail(std::string_view key, std::size_t line, const std::string& why) const {
    std::string k(key);
    for (;;) {
      if (const auto o = override_of(k))
        throw parameter_error("--set " + *o, std::string(key) + ": " + why);
      const auto dot = k.rfind('.');
      if (dot == std::string::npos) break;
      k.resize(dot);
    }
    throw file_error(path_, line, std::string(key) + ": " + why);
  }

  /// One past the last line of the file (where a missing table or key would have to go).
  std::size_t end_line() const noexcept {
    const auto& s = root_.source();
    return s.end ? static_cast<std::size_t>(s.end.line) + 1 : 1;
  }

 private:
  static std::string trim(std::string_view s) {
    const auto a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
    return a == std::string_view::npos ? std::string() : std::string(s.substr(a, b - a + 1));
  }
  // Text that is not TOML but plainly meant as a string: no blanks, quotes, brackets, braces,
  // '=', '#' or ',' (a name, a file name such as 23573.cld).
  static bool bare_word(const std::string& v) {
    return !v.empty() && v.find_first_of(" \t\"'=[]{},#") == std::string::npos;
  }

  std::string path_;
  toml::table root_;
  std::map<std::string, std::string> overrides_;  // dotted key -> "KEY=VALUE"
};

/// Reads the keys of one table of a toml_document; `expect` reports a key that is not known.
/// Every error names the file, the line and the dotted key (toml_document::fail).
class toml_table_reader {
 public:
  /// `name` is the table's dotted name ("" for the root); `t` may be null for an absent optional
  /// table (then every key is absent).
  toml_table_reader(const toml_document& doc, const toml::table* t, std::string name)
      : doc_(&doc), t_(t), name_(std::move(name)) {}

  const std::string& name() const noexcept { return name_; }
  bool present() const noexcept { return t_ != nullptr; }
  /// Dotted name of a key of this table.
  std::string key_path(std::string_view key) const {
    return name_.empty() ? std::string(key) : name_ + "." + std::string(key);
  }
  /// Line of a key's value, or of the table (one past the file's end when the table is absent).
  std::size_t line_of(std::string_view key) const {
    if (t_) {
      if (const toml::node* n = t_->get(key); n && n->source().begin)
        return static_cast<std::size_t>(n->source().begin.line);
      if (t_->source().begin) return static_cast<std::size_t>(t_->source().begin.line);
    }
    return doc_->end_line();
  }
  /// "file:line: key: " of `key` (or "--set KEY=VALUE: key: " for an override), for notes.
  std::string where(std::string_view key) const {
    if (const auto o = doc_->override_of(key_path(key)))
      return "--set " + *o + ": " + key_path(key) + ": ";
    return doc_->path() + ":" + std::to_string(line_of(key)) + ": " + key_path(key) + ": ";
  }
  /// The error about `key` at its line (or the table's).
  [[noreturn]] void fail(std::string_view key, const std::string& why) const {
    doc_->fail(key_path(key), line_of(key), why);
  }
  /// The error about an element of `key` (e.g. "rotor.chord[2]") at the element's line.
  [[noreturn]] void fail_at(const toml::node& n, const std::string& what,
                            const std::string& why) const {
    const std::size_t line =
        n.source().begin ? static_cast<std::size_t>(n.source().begin.line) : doc_->end_line();
    doc_->fail(key_path(what), line, why);
  }

  bool has(std::string_view key) const { return t_ && t_->get(key) != nullptr; }
  /// The node of `key`, or nullptr.
  const toml::node* get(std::string_view key) const { return t_ ? t_->get(key) : nullptr; }
  /// The node of a required key.
  const toml::node& require(std::string_view key) {
    const toml::node* n = get(key);
    if (!n)
      fail(key, present() ? "missing (required)"
                          : "missing, and so is the table [" + name_ + "] (required)");
    return *n;
  }

  /// A finite number (integer or floating point) from a node.
  double number_of(const toml::node& n, const std::string& what) const {
    if (!(n.is_integer() || n.is_floating_point()))
      fail_at(n, what, "expected a number, found " + std::string(toml_type_name(n)));
    const double v =
        n.is_integer() ? static_cast<double>(*n.value<std::int64_t>()) : *n.value<double>();
    if (!std::isfinite(v)) fail_at(n, what, "must be finite");
    return v;
  }
  double number(std::string_view key) { return number_of(require(key), std::string(key)); }
  std::optional<double> optional_number(std::string_view key) {
    const toml::node* n = get(key);
    if (!n) return std::nullopt;
    return number_of(*n, std::string(key));
  }
  double number_or(std::string_view key, double fallback) {
    return optional_number(key).value_or(fallback);
  }
  /// A number > 0 (`positive`) or >= 0.
  double checked(std::string_view key, double v, bool positive) const {
    if (positive ? !(v > 0) : !(v >= 0))
      fail(key, std::string("must be ") + (positive ? "> 0" : ">= 0") + ", got " +
                    azimuth::detail::fmt(v));
    return v;
  }

  /// An integer in [lo, hi].
  long integer_of(const toml::node& n, const std::string& what, long lo, long hi) const {
    if (!n.is_integer())
      fail_at(n, what, "expected an integer, found " + std::string(toml_type_name(n)));
    const auto v = *n.value<std::int64_t>();
    if (v < lo || v > hi)
      fail_at(n, what,
              "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                  std::to_string(v));
    return static_cast<long>(v);
  }
  long integer(std::string_view key, long lo, long hi) {
    return integer_of(require(key), std::string(key), lo, hi);
  }
  long integer_or(std::string_view key, long fallback, long lo, long hi) {
    const toml::node* n = get(key);
    return n ? integer_of(*n, std::string(key), lo, hi) : fallback;
  }

  std::string string_of(const toml::node& n, const std::string& what) const {
    if (!n.is_string())
      fail_at(n, what, "expected a string, found " + std::string(toml_type_name(n)));
    return *n.value<std::string>();
  }
  std::string string(std::string_view key) { return string_of(require(key), std::string(key)); }
  std::string string_or(std::string_view key, const std::string& fallback) {
    const toml::node* n = get(key);
    return n ? string_of(*n, std::string(key)) : fallback;
  }
  /// A string that must be one of `choices`.
  std::string choice_or(std::string_view key, const std::string& fallback,
                        const std::vector<std::string>& choices) {
    const std::string v = string_or(key, fallback);
    for (const auto& c : choices)
      if (c == v) return v;
    fail(key, "unknown value '" + v + "', expected one of: " + join(choices));
  }

  /// A required string that must be one of `choices`.
  std::string choice(std::string_view key, const std::vector<std::string>& choices) {
    const std::string v = string(key);
    for (const auto& c : choices)
      if (c == v) return v;
    fail(key, "unknown value '" + v + "', expected one of: " + join(choices));
  }

  /// An array of finite numbers from a node, of exactly `size` elements unless `size` is 0; an
  /// element's error names "what[i]" at the element's line.
  std::vector<double> numbers_of(const toml::node& n, const std::string& what,
                                 std::size_t size = 0) const {
    const toml::array* a = n.as_array();
    if (!a)
      fail_at(n, what, "expected an array of numbers, found " + std::string(toml_type_name(n)));
    if (size && a->size() != size)
      fail_at(n, what,
              "expected " + std::to_string(size) + " numbers, found " + std::to_string(a->size()));
    std::vector<double> out;
    out.reserve(a->size());
    for (std::size_t i = 0; i < a->size(); ++i)
      out.push_back(number_of((*a)[i], what + "[" + std::to_string(i) + "]"));
    return out;
  }
  std::vector<double> numbers(std::string_view key, std::size_t size = 0) {
    return numbers_of(require(key), std::string(key), size);
  }

  /// The tables of an array of tables `[[key]]` (empty when absent); another type is an error.
  std::vector<const toml::table*> tables(std::string_view key) {
    std::vector<const toml::table*> out;
    const toml::node* n = get(key);
    if (!n) return out;
    const toml::array* a = n->as_array();
    if (!a || !a->is_array_of_tables())
      fail(key,
           "expected [[" + key_path(key) + "]] tables, found " + std::string(toml_type_name(*n)));
    for (const auto& e : *a) out.push_back(e.as_table());
    return out;
  }

  /// The document this table belongs to.
  const toml_document& document() const noexcept { return *doc_; }
  /// The table (null when absent).
  const toml::table* node() const noexcept { return t_; }

  bool boolean_or(std::string_view key, bool fallback) {
    const toml::node* n = get(key);
    if (!n) return fallback;
    if (!n->is_boolean())
      fail(key, "expected true or false, found " + std::string(toml_type_name(*n)));
    return *n->value<bool>();
  }

  /// A sub-table (required or optional); a key of another type is an error.
  const toml::table* table(std::string_view key, bool required) {
    const toml::node* n = get(key);
    if (!n) {
      if (required) fail(key, "missing table [" + key_path(key) + "] (required)");
      return nullptr;
    }
    if (!n->is_table()) fail(key, "expected a table, found " + std::string(toml_type_name(*n)));
    return n->as_table();
  }

  /// Throws for the key of the table (the first in the file) that is not one of `known`,
  /// listing the known keys and suggesting the closest one. Call it before reading the keys, so
  /// that a misspelt key is reported as such rather than as a missing one.
  void expect(const std::vector<std::string>& known) const {
    if (!t_) return;
    const toml::key* worst = nullptr;
    std::size_t worst_line = 0;
    for (auto&& [k, v] : *t_) {
      if (std::find(known.begin(), known.end(), std::string(k.str())) != known.end()) continue;
      const std::size_t line =
          k.source().begin ? static_cast<std::size_t>(k.source().begin.line) : doc_->end_line();
      if (!worst || line < worst_line) {
        worst = &k;
        worst_line = line;
      }
    }
    if (!worst) return;
    const std::string key(worst->str());
    std::string hint;
    std::size_t best = 3;
    for (const auto& c : known)
      if (const std::size_t d = edit_distance(key, c); d < best) {
        best = d;
        hint = " (did you mean " + c + "?)";
      }
    doc_->fail(key_path(key), worst_line,
               "unknown key" + (name_.empty() ? std::string() : " in [" + name_ + "]") + hint +
                   "; known keys: " + join(known));
  }

  /// Levenshtein distance (for suggestions).
  static std::size_t edit_distance(const std::string& a, const std::string& b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
      std::size_t diag = row[0];
      row[0] = i;
      for (std::size_t j = 1; j <= b.size(); ++j) {
        const std::size_t up = row[j];
        row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
        diag = up;
      }
    }
    return row[b.size()];
  }

  static std::string join(const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
    return s;
  }

 private:
  const toml_document* doc_;
  const toml::table* t_;
  std::string name_;
};

}  // namespace azimuth::io
