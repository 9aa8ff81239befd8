// Reads the reference tables of data/beam_benchmarks.md (one source of truth for the numbers).
#pragma once

#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace beam_reference {

/// Rows of the first markdown table after the heading that starts with `heading`; each row is
/// its cells (the header row included, the |---| separator skipped). Cells like "inf" are kept
/// as text.
inline std::vector<std::vector<std::string>> table(const std::string& heading) {
  std::ifstream in(std::string(AZIMUTH_DATA_DIR "/beam_benchmarks.md"));
  if (!in) throw std::runtime_error("cannot open data/beam_benchmarks.md");
  std::string line;
  bool found = false;
  std::vector<std::vector<std::string>> rows;
  while (std::getline(in, line)) {
    if (!found) {
      found = line.rfind(heading, 0) == 0;
      continue;
    }
    if (line.rfind("## ", 0) == 0) break;
    if (line.empty() || line[0] != '|') {
      if (!rows.empty()) break;
      continue;
    }
    if (line.find("---") != std::string::npos) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line.substr(1));
    std::string c;
    while (std::getline(ss, c, '|')) {
      const auto a = c.find_first_not_of(' '), b = c.find_last_not_of(' ');
      cells.push_back(a == std::string::npos ? "" : c.substr(a, b - a + 1));
    }
    rows.push_back(cells);
  }
  if (rows.empty()) throw std::runtime_error("no table after '" + heading + "'");
  return rows;
}

inline double number(const std::string& s) {
  return std::stod(s);
}

}  // namespace beam_reference
