#include <iostream>
#include <string>
#include <vector>

#include "maintbot/cli/commands.hpp"

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  return maintbot::cli::run_cli(args, std::cout, std::cerr);
}
