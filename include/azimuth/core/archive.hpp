// Saving and restoring state values (restart files): a line-oriented text archive, exact for
// floating-point values (hexadecimal), with one `serialize` function per state type.
#pragma once

#include <array>
#include <charconv>
#include <cinttypes>
#include <concepts>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "azimuth/core/error.hpp"
#include "azimuth/core/types.hpp"

namespace azimuth {

// A state type T is archivable when a function `serialize(Ar& ar, T& x)` is found for it (by
// argument-dependent lookup, next to the type) that calls `ar("member", x.member)` for each member;
// the same function saves (Ar = archive_writer) and restores (Ar = archive_reader). Numbers,
// booleans, strings, Eigen vectors and matrices, std::array, std::vector, std::optional and
// std::pair of these are built in; scopes nest as "a.b.c". Floating-point values are written in
// hexadecimal (printf %a), so a restored double or float is bit for bit the saved one.
//
// File format (docs/rotor_cases.md, Restart files): a first line "azimuth-archive 1", then one
// entry per line: `<path> <kind> <payload>`, kind `f` (count, then hex floats), `i` (count, then
// integers) or `s` (a string, with \\ and \n escaped).

namespace detail {
template <class T>
struct is_std_vector : std::false_type {};
template <class T, class A>
struct is_std_vector<std::vector<T, A>> : std::true_type {};
template <class T>
struct is_std_array : std::false_type {};
template <class T, std::size_t N>
struct is_std_array<std::array<T, N>> : std::true_type {};
template <class T>
struct is_optional : std::false_type {};
template <class T>
struct is_optional<std::optional<T>> : std::true_type {};
template <class T>
struct is_pair : std::false_type {};
template <class A, class B>
struct is_pair<std::pair<A, B>> : std::true_type {};
template <class T>
concept eigen_dense = requires(const T& m) {
  typename T::Scalar;
  { m.rows() } -> std::convertible_to<Eigen::Index>;
  { m.cols() } -> std::convertible_to<Eigen::Index>;
  m.data();
};
template <class T>
concept arithmetic = std::is_arithmetic_v<T>;

inline std::string escape(std::string_view s) {
  std::string out;
  for (char c : s) {
    if (c == '\\')
      out += "\\\\";
    else if (c == '\n')
      out += "\\n";
    else
      out += c;
  }
  return out;
}
inline std::string unescape(std::string_view s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '\\' && i + 1 < s.size()) {
      out += s[i + 1] == 'n' ? '\n' : s[i + 1];
      ++i;
    } else {
      out += s[i];
    }
  }
  return out;
}
/// A scope of an archive (writer or reader) for its lifetime: names inside are "<scope>.<name>".
template <class Archive>
class archive_scope {
 public:
  archive_scope(Archive& a, std::string_view name) : a_(a) { a_.push(name); }
  ~archive_scope() { a_.pop(); }
  archive_scope(const archive_scope&) = delete;
  archive_scope& operator=(const archive_scope&) = delete;

 private:
  Archive& a_;
};

inline std::string hex(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%a", v);
  return buf;
}
}  // namespace detail

/// Writes state values to a text archive (see the format above). Entries are kept in memory and
/// written by `save` (to a temporary file renamed over the target, so an interrupted save never
/// leaves a truncated restart file).
class archive_writer {
  friend class detail::archive_scope<archive_writer>;

 public:
  archive_writer() = default;

  /// Saves value x under `name` in the current scope.
  template <class T>
  void operator()(std::string_view name, const T& x) {
    push(name);
    put(x);
    pop();
  }

  /// Opens a scope (names inside become "<scope>.<name>") for the lifetime of the returned guard.
  [[nodiscard]] detail::archive_scope<archive_writer> scope(std::string_view name) {
    return {*this, name};
  }

  /// The archive's text.
  std::string text() const {
    std::string out = "azimuth-archive 1\n";
    for (const auto& l : lines_) out += l + '\n';
    return out;
  }
  /// Writes the archive to `path` (through `path.tmp`, renamed). Throws file_error.
  void save(const std::string& path) const {
    const std::string tmp = path + ".tmp";
    {
      std::ofstream f(tmp, std::ios::binary);
      if (!f) throw file_error(path, 0, "cannot write the archive (" + tmp + ")");
      f << text();
      if (!f) throw file_error(path, 0, "cannot write the archive (disk full?)");
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0)
      throw file_error(path, 0, "cannot rename " + tmp + " to the archive");
  }

 private:
  void push(std::string_view name) { path_.emplace_back(name); }
  void pop() { path_.pop_back(); }
  std::string path() const {
    std::string p;
    for (const auto& s : path_) {
      if (!p.empty()) p += '.';
      p += s;
    }
    return p;
  }
  // One entry line: path, kind, payload (appended piece by piece: GCC 12 reports a false
  // -Wrestrict on chains of std::string operator+, bug 105329).
  void line(char kind, const std::string& payload) {
    std::string l = path();
    l += ' ';
    l += kind;
    l += ' ';
    l += payload;
    lines_.push_back(std::move(l));
  }
  template <class T>
  void put(const T& x) {
    if constexpr (std::is_same_v<T, bool>) {
      line('i', x ? "1 1" : "1 0");
    } else if constexpr (std::is_enum_v<T>) {
      line('i', "1 " + std::to_string(static_cast<long long>(static_cast<std::int64_t>(x))));
    } else if constexpr (std::is_integral_v<T>) {
      line('i', "1 " + std::to_string(x));
    } else if constexpr (std::is_floating_point_v<T>) {
      line('f', "1 " + detail::hex(static_cast<double>(x)));
    } else if constexpr (std::is_convertible_v<const T&, std::string_view>) {
      line('s', detail::escape(std::string_view(x)));
    } else if constexpr (detail::eigen_dense<T>) {
      std::string l = std::to_string(x.rows());
      l += 'x';
      l += std::to_string(x.cols());
      for (Eigen::Index j = 0; j < x.cols(); ++j)
        for (Eigen::Index i = 0; i < x.rows(); ++i) {
          l += ' ';
          l += detail::hex(double(x(i, j)));
        }
      line('f', l);
    } else if constexpr (detail::is_std_vector<T>::value || detail::is_std_array<T>::value) {
      using E = typename T::value_type;
      if constexpr (detail::arithmetic<E> && !std::is_same_v<E, bool>) {
        std::string l = std::to_string(x.size());
        for (const auto& v : x) {
          l += ' ';
          if constexpr (std::is_floating_point_v<E>)
            l += detail::hex(static_cast<double>(v));
          else
            l += std::to_string(v);
        }
        line(std::is_floating_point_v<E> ? 'f' : 'i', l);
      } else {
        (*this)("size", x.size());
        for (std::size_t i = 0; i < x.size(); ++i) (*this)(std::to_string(i), x[i]);
      }
    } else if constexpr (detail::is_optional<T>::value) {
      (*this)("present", x.has_value());
      if (x) (*this)("value", *x);
    } else if constexpr (detail::is_pair<T>::value) {
      (*this)("first", x.first);
      (*this)("second", x.second);
    } else {
      serialize(*this, const_cast<T&>(x));  // serialize only reads through a writer
    }
  }

  std::vector<std::string> path_;
  std::vector<std::string> lines_;
};

/// Reads state values from a text archive written by archive_writer. Every lookup of a missing
/// entry, or of an entry of the wrong kind or size, throws file_error naming the file, the line
/// and the entry.
class archive_reader {
  friend class detail::archive_scope<archive_reader>;

 public:
  /// Parses the archive in `path` (file_error if it cannot be read or is not an archive).
  explicit archive_reader(const std::string& path) : file_(path) {
    std::ifstream f(path, std::ios::binary);
    if (!f) throw file_error(path, 0, "cannot open the archive");
    std::stringstream ss;
    ss << f.rdbuf();
    parse(ss.str());
  }
  /// Parses archive text (file name for messages).
  archive_reader(const std::string& text, std::string name) : file_(std::move(name)) {
    parse(text);
  }

  /// Restores x from the entry `name` of the current scope.
  template <class T>
  void operator()(std::string_view name, T& x) {
    push(name);
    get(x);
    pop();
  }

  /// True when the current scope has an entry or sub-scope `name`.
  bool has(std::string_view name) const {
    const std::string p = path_of(name);
    auto it = entries_.lower_bound(p);
    return it != entries_.end() && (it->first == p || (it->first.size() > p.size() &&
                                                       it->first.compare(0, p.size(), p) == 0 &&
                                                       it->first[p.size()] == '.'));
  }

  /// Opens a scope for the lifetime of the guard.
  [[nodiscard]] detail::archive_scope<archive_reader> scope(std::string_view name) {
    return {*this, name};
  }

  /// Name of the archive (for messages).
  const std::string& file() const noexcept { return file_; }

  /// Throws file_error at the entry `name` of the current scope (line 0 if it does not exist).
  [[noreturn]] void fail(std::string_view name, const std::string& why) const {
    const std::string p = path_of(name);
    const auto it = entries_.find(p);
    throw file_error(file_, it != entries_.end() ? it->second.line : 0, p + ": " + why);
  }

 private:
  struct entry {
    char kind = 0;
    std::string payload;
    std::size_t line = 0;
  };

  void parse(const std::string& text) {
    std::size_t pos = 0, line = 0;
    bool header = false;
    while (pos <= text.size()) {
      const std::size_t end = std::min(text.find('\n', pos), text.size());
      const std::string_view l(text.data() + pos, end - pos);
      pos = end + 1;
      ++line;
      if (!header) {
        if (l != "azimuth-archive 1")
          throw file_error(file_, line,
                           "not an azimuth archive (the first line must be "
                           "'azimuth-archive 1')");
        header = true;
        continue;
      }
      if (l.empty()) continue;
      const std::size_t a = l.find(' ');
      if (a == std::string_view::npos || a + 2 >= l.size() + 1 || l.size() < a + 3 ||
          l[a + 2] != ' ')
        throw file_error(file_, line, "malformed archive entry");
      entry e{l[a + 1], std::string(l.substr(a + 3)), line};
      if (e.kind != 'f' && e.kind != 'i' && e.kind != 's')
        throw file_error(file_, line, "unknown entry kind '" + std::string(1, e.kind) + "'");
      entries_[std::string(l.substr(0, a))] = std::move(e);
    }
    if (!header) throw file_error(file_, 0, "empty archive");
  }

  void push(std::string_view name) { path_.emplace_back(name); }
  void pop() { path_.pop_back(); }
  std::string path() const {
    std::string p;
    for (const auto& s : path_) {
      if (!p.empty()) p += '.';
      p += s;
    }
    return p;
  }
  std::string path_of(std::string_view name) const {
    const std::string p = path();
    return p.empty() ? std::string(name) : p + "." + std::string(name);
  }
  const entry& find(char kind) const {
    const std::string p = path();
    const auto it = entries_.find(p);
    if (it == entries_.end())
      throw file_error(file_, 0,
                       "no entry '" + p + "' (an archive of another model or version of azimuth)");
    if (it->second.kind != kind)
      throw file_error(file_, it->second.line, p + ": expected a " + kind_name(kind) + " entry");
    return it->second;
  }
  static std::string kind_name(char k) {
    return k == 'f' ? "floating-point" : k == 'i' ? "integer" : "string";
  }
  // The numbers of an entry: count (or RxC), then the values.
  std::vector<std::string_view> tokens(const entry& e) const {
    std::vector<std::string_view> t;
    std::string_view s(e.payload);
    while (!s.empty()) {
      const std::size_t b = s.find_first_not_of(' ');
      if (b == std::string_view::npos) break;
      s.remove_prefix(b);
      const std::size_t n = std::min(s.find(' '), s.size());
      t.push_back(s.substr(0, n));
      s.remove_prefix(n);
    }
    return t;
  }
  double to_double(const entry& e, std::string_view tok) const {
    const std::string s(tok);
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (end != s.c_str() + s.size())
      throw file_error(file_, e.line, path() + ": bad number '" + s + "'");
    return v;
  }
  long long to_integer(const entry& e, std::string_view tok) const {
    long long v = 0;
    const auto r = std::from_chars(tok.data(), tok.data() + tok.size(), v);
    if (r.ec != std::errc{} || r.ptr != tok.data() + tok.size())
      throw file_error(file_, e.line, path() + ": bad integer '" + std::string(tok) + "'");
    return v;
  }
  // count-prefixed values of kind k; expect: the count wanted, or -1 for any
  std::vector<std::string_view> values(const entry& e, long long expect) const {
    auto t = tokens(e);
    if (t.empty()) throw file_error(file_, e.line, path() + ": missing count");
    const long long n = to_integer(e, t[0]);
    if (n < 0 || static_cast<std::size_t>(n) != t.size() - 1)
      throw file_error(file_, e.line, path() + ": count does not match the values");
    if (expect >= 0 && n != expect)
      throw file_error(
          file_, e.line,
          path() + ": expected " + std::to_string(expect) + " values, found " + std::to_string(n));
    t.erase(t.begin());
    return t;
  }

  template <class T>
  void get(T& x) {
    if constexpr (std::is_same_v<T, bool>) {
      const auto& e = find('i');
      x = to_integer(e, values(e, 1)[0]) != 0;
    } else if constexpr (std::is_enum_v<T>) {
      const auto& e = find('i');
      x = static_cast<T>(to_integer(e, values(e, 1)[0]));
    } else if constexpr (std::is_integral_v<T>) {
      const auto& e = find('i');
      x = static_cast<T>(to_integer(e, values(e, 1)[0]));
    } else if constexpr (std::is_floating_point_v<T>) {
      const auto& e = find('f');
      x = static_cast<T>(to_double(e, values(e, 1)[0]));
    } else if constexpr (std::is_same_v<T, std::string>) {
      x = detail::unescape(find('s').payload);
    } else if constexpr (detail::eigen_dense<T>) {
      const auto& e = find('f');
      auto t = tokens(e);
      if (t.empty()) throw file_error(file_, e.line, path() + ": missing size");
      const std::size_t xpos = t[0].find('x');
      if (xpos == std::string_view::npos)
        throw file_error(file_, e.line, path() + ": expected a matrix size RxC");
      const long long r = to_integer(e, t[0].substr(0, xpos));
      const long long c = to_integer(e, t[0].substr(xpos + 1));
      if (r < 0 || c < 0 || static_cast<std::size_t>(r * c) != t.size() - 1)
        throw file_error(file_, e.line, path() + ": size does not match the values");
      if constexpr (T::RowsAtCompileTime != Eigen::Dynamic ||
                    T::ColsAtCompileTime != Eigen::Dynamic) {
        if ((T::RowsAtCompileTime != Eigen::Dynamic && r != T::RowsAtCompileTime) ||
            (T::ColsAtCompileTime != Eigen::Dynamic && c != T::ColsAtCompileTime))
          throw file_error(file_, e.line, path() + ": wrong matrix size");
      }
      x.resize(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c));
      std::size_t k = 1;
      for (Eigen::Index j = 0; j < x.cols(); ++j)
        for (Eigen::Index i = 0; i < x.rows(); ++i)
          x(i, j) = static_cast<typename T::Scalar>(to_double(e, t[k++]));
    } else if constexpr (detail::is_std_vector<T>::value || detail::is_std_array<T>::value) {
      using E = typename T::value_type;
      constexpr bool fixed = detail::is_std_array<T>::value;
      if constexpr (detail::arithmetic<E> && !std::is_same_v<E, bool>) {
        const auto& e = find(std::is_floating_point_v<E> ? 'f' : 'i');
        long long expect = -1;
        if constexpr (fixed) expect = static_cast<long long>(std::tuple_size_v<T>);
        const auto v = values(e, expect);
        if constexpr (!fixed) x.resize(v.size());
        for (std::size_t i = 0; i < v.size(); ++i) {
          if constexpr (std::is_floating_point_v<E>)
            x[i] = static_cast<E>(to_double(e, v[i]));
          else
            x[i] = static_cast<E>(to_integer(e, v[i]));
        }
      } else {
        std::size_t n = 0;
        (*this)("size", n);
        if constexpr (fixed) {
          if (n != x.size()) fail("size", "expected " + std::to_string(x.size()) + " elements");
        } else {
          x.resize(n);
        }
        for (std::size_t i = 0; i < n; ++i) (*this)(std::to_string(i), x[i]);
      }
    } else if constexpr (detail::is_optional<T>::value) {
      bool present = false;
      (*this)("present", present);
      if (present) {
        typename T::value_type v{};
        (*this)("value", v);
        x = std::move(v);
      } else {
        x.reset();
      }
    } else if constexpr (detail::is_pair<T>::value) {
      (*this)("first", x.first);
      (*this)("second", x.second);
    } else {
      serialize(*this, x);
    }
  }

  std::string file_;
  std::map<std::string, entry> entries_;
  std::vector<std::string> path_;
};

}  // namespace azimuth
