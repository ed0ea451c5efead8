#include "maintbot/sim/detail/mujoco_support.hpp"

#include <spdlog/spdlog.h>

#include <array>
#include <cstring>
#include <fstream>
#include <mutex>
#include <sstream>

#include "maintbot/core/error.hpp"

namespace maintbot::sim {
namespace {

void throw_on_error(const char* message) {
  throw SimulationError(std::string("MuJoCo: ") + message);
}

void log_warning(const char* message) { spdlog::warn("MuJoCo: {}", message); }

struct VfsDeleter {
  void operator()(mjVFS* vfs) const noexcept {
    mj_deleteVFS(vfs);
    delete vfs;
  }
};

}  // namespace

void install_mujoco_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = throw_on_error;
    mju_user_warning = log_warning;
  });
}

ModelPtr compile_mjcf(const MjcfSource& source, const std::string& label) {
  install_mujoco_handlers();
  // mjVFS holds 2000 fixed-size names (about 2 MB): never on the stack.
  std::unique_ptr<mjVFS, VfsDeleter> vfs(new mjVFS);
  mj_defaultVFS(vfs.get());
  for (const VirtualFile& file : source.files) {
    const int size = static_cast<int>(file.text.size());
    if (mj_makeEmptyFileVFS(vfs.get(), file.name.c_str(), size) != 0) {
      throw InputError({label}, "cannot add '" + file.name + "' to MuJoCo's virtual file system");
    }
    const int index = mj_findFileVFS(vfs.get(), file.name.c_str());
    std::memcpy(vfs->filedata[index], file.text.data(), file.text.size());
  }
  std::array<char, 1024> error{};
  mjModel* m =
      mj_loadXML(source.main_file.c_str(), vfs.get(), error.data(), static_cast<int>(error.size()));
  if (m == nullptr) {
    throw InputError({label}, std::string("MJCF does not compile: ") + error.data());
  }
  if (error[0] != '\0') spdlog::warn("MJCF {}: {}", label, error.data());
  return ModelPtr(m);
}

std::string read_text_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError({path}, "cannot read file");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

int require_id(const mjModel* m, mjtObj type, const std::string& name) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0) {
    throw InputError({}, std::string("MJCF has no ") + mju_type2Str(type) + " named '" + name + "'",
                     name);
  }
  return id;
}

}  // namespace maintbot::sim
