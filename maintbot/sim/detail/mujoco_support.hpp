// Thin RAII and loading helpers around the MuJoCo 2.2.2 C API. Private to sim: only sim's sources
// and tests include it (DESIGN.md: MuJoCo types only inside sim; a test checks the seam).
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "maintbot/sim/mjcf_source.hpp"

namespace maintbot::sim {

struct ModelDeleter {
  void operator()(mjModel* m) const noexcept { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const noexcept { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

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
