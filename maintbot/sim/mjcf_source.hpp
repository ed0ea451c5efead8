// An MJCF document held in memory, and the error MuJoCo's simulation can end in: the parts of the
// simulator's vocabulary that code outside sim may hold without seeing MuJoCo itself.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace maintbot::sim {

// MuJoCo reported an error during simulation (mju_error): the simulation state is unusable.
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An in-memory MJCF file (name without directory, text).
struct VirtualFile {
  std::string name;
  std::string text;
};

// An MJCF document to compile: `main_file` names the entry in `files` to load; the others can be
// <include>d by name.
struct MjcfSource {
  std::string main_file;
  std::vector<VirtualFile> files;
};

}  // namespace maintbot::sim
