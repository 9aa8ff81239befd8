// The drivers' command-line exit statuses: 0 after --help, 2 for every command-line error (not
// CLI11's own codes 105, 106, 109, 114, ...), as docs/rotor_cases.md and the drivers' --help say.
#pragma once

#include <CLI/CLI.hpp>
#include <optional>

namespace azimuth_examples {

/// Exit status of a driver for a command-line (usage) error.
inline constexpr int exit_usage = 2;

/// Prints a CLI11 error as CLI11 does (the help for --help / --help-all, else the message and
/// the "Run with --help" hint on stderr) and returns the driver's exit status: 0 for --help and
/// --version, exit_usage (2) for every other error: a parse error, a failed validator, a missing
/// or extra argument, or a CLI::ValidationError the driver throws itself after parsing.
inline int cli_exit(const CLI::App& app, const CLI::Error& e) {
  const int code = app.exit(e);
  return code == static_cast<int>(CLI::ExitCodes::Success) ? 0 : exit_usage;
}

/// Parses the command line. Returns the exit status when the driver must stop now (help
/// printed: 0; a command-line error printed: 2), nothing when it should run. Replaces
/// CLI11_PARSE:
///
///     if (const auto rc = azimuth_examples::parse_command_line(app, argc, argv)) return *rc;
inline std::optional<int> parse_command_line(CLI::App& app, int argc, const char* const* argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::Error& e) {
    return cli_exit(app, e);
  }
  return std::nullopt;
}

}  // namespace azimuth_examples
