// Reading a rotor case file (TOML, toml++): every key of docs/rotor_cases.md into a rotor_case,
// with command-line overrides; one error per mistake naming the file, the line and the key.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "azimuth/case/rotor_case.hpp"
#include "azimuth/detail/config.hpp"

namespace azimuth::io {

/// How a case file is read.
struct rotor_case_options {
  /// Overrides "KEY=VALUE" (TOML values), applied in order after the file is parsed, before any
  /// key is read (toml_document::set).
  std::vector<std::string> overrides;
  /// Where relative file names are looked up after the case file's own directory (e.g. the
  /// azimuth data directory with the shipped airfoil tables).
  std::vector<std::filesystem::path> data_dirs;
};

/// Reads a rotor case file (keys and defaults in docs/rotor_cases.md). Relative file names are
/// looked up in the case file's directory, then in opt.data_dirs. Keys that are valid but do
/// not apply (a thin airfoil's lift_slope next to tables only) are listed in rotor_case::notes.
/// Throws, for the first mistake found, file_error(case file, line, "<key>: <why>") (unknown key,
/// wrong type, missing table or key, a file that does not exist or cannot be read, a bad value), or
/// parameter_error ("--set KEY=VALUE", why) when the mistake is in an override.
AZIMUTH_CASE_READER_DECL rotor_case read_rotor_case(const std::filesystem::path& file,
                                                    const rotor_case_options& opt = {});

}  // namespace azimuth::io

// The definitions (toml++), unless azimuth::compiled holds them (detail/config.hpp)
#if !AZIMUTH_CASE_READER_DECLARATION_ONLY
#include "azimuth/io/detail/rotor_case_reader.hxx"
#endif
