// The maintbot command line (DESIGN.md, "Command line"). run_cli() is main() minus the process:
// it parses arguments, runs one subcommand and returns the exit code.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace maintbot::cli {

enum ExitCode : int { kSuccess = 0, kTaskFailed = 1, kBadInput = 2 };

// `out` receives the command's result (text, or one JSON document with --json); `err` receives
// errors. Logging goes to stderr through spdlog.
[[nodiscard]] int run_cli(const std::vector<std::string>& args, std::ostream& out,
                          std::ostream& err);

}  // namespace maintbot::cli
