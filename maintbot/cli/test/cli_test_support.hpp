// Runs the command line in-process and captures what it prints, for the CLI tests.
#pragma once

#include <sstream>
#include <string>
#include <vector>

#include "maintbot/cli/commands.hpp"

namespace maintbot::cli::test {

struct Result {
  int code;
  std::string out, err;
};

inline Result run(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  const int code = run_cli(args, out, err);
  return {code, out.str(), err.str()};
}

}  // namespace maintbot::cli::test
