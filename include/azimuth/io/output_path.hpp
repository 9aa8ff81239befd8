// Output paths of the drivers: an output that is one of the run's inputs is refused before
// anything is written (issue 18: `rotor CASE.toml --csv CASE.toml` overwrote the case file).
#pragma once

#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "azimuth/core/error.hpp"

namespace azimuth::io {

/// True when the paths `a` and `b` name the same file: the same file system object when both
/// exist (hard links and symbolic links included), else the same absolute, normalized path
/// with the symbolic links of its existing part resolved. Empty paths name nothing.
inline bool same_file(const std::string& a, const std::string& b) {
  namespace fs = std::filesystem;
  if (a.empty() || b.empty()) return false;
  std::error_code ec;
  if (fs::exists(a, ec) && fs::exists(b, ec)) {
    const bool eq = fs::equivalent(a, b, ec);
    if (!ec) return eq;
  }
  const fs::path ca = fs::weakly_canonical(fs::absolute(a, ec), ec);
  const fs::path cb = fs::weakly_canonical(fs::absolute(b, ec), ec);
  return ca.lexically_normal() == cb.lexically_normal();
}

/// Throws parameter_error(option_name, ...) when `output` (a file or directory the run will
/// write; empty: none) is one of `inputs` (files the run reads). Call it for every output
/// option before the run writes anything, e.g.
///
///     io::require_distinct_output(csv_path, {case_path}, "--csv");
inline void require_distinct_output(const std::string& output,
                                    const std::vector<std::string>& inputs,
                                    const std::string& option_name) {
  for (const auto& in : inputs)
    if (same_file(output, in))
      throw parameter_error(option_name, "'" + output + "' is the input file '" + in +
                                             "': refusing to overwrite an input; give another "
                                             "output path");
}

}  // namespace azimuth::io
