// Thin RAII and loading helpers around the MuJoCo 2.2.2 C API. Only the sim module (and the CLI)
// include MuJoCo headers (DESIGN.md).
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace maintbot::sim {

// MuJoCo reported an error during simulation (mju_error): the simulation state is unusable.
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ModelDeleter {
  void operator()(mjModel* m) const noexcept { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const noexcept { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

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

// Replaces MuJoCo's default handlers (the error handler waits for Enter, then exits): errors
// throw SimulationError, warnings go to the log. Idempotent and thread-safe.
void install_mujoco_handlers();

// Compiles an MJCF source; throws InputError with MuJoCo's message (and `label` as the file).
[[nodiscard]] ModelPtr compile_mjcf(const MjcfSource& source, const std::string& label);

// Reads a text file; throws InputError when it cannot be read.
[[nodiscard]] std::string read_text_file(const std::string& path);

// Ids by name; throw InputError naming the missing element.
[[nodiscard]] int require_id(const mjModel* m, mjtObj type, const std::string& name);

}  // namespace maintbot::sim
