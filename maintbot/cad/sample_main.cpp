// maintbot_cad_sample <housing|shaft|bracket|converted|open|grid> <file.step> [solids]: writes
// one of cad's sample assemblies (samples.hpp) as STEP, e.g. to try `maintbot import` on.
#include <cstdio>
#include <exception>
#include <string>

#include "maintbot/cad/samples.hpp"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr,
                 "usage: %s <housing|shaft|bracket|converted|open|grid> <file.step> [solids]\n",
                 argv[0]);
    return 2;
  }
  const auto sample = maintbot::cad::sample_from_name(argv[1]);
  if (!sample) {
    std::fprintf(stderr, "unknown sample '%s'\n", argv[1]);
    return 2;
  }
  try {
    maintbot::cad::write_sample_step(*sample, argv[2], argc > 3 ? std::stoi(argv[3]) : 100);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
