#include "maintbot/core/data_dir.hpp"

#include <cstdlib>
#include <system_error>

#include "maintbot/core/error.hpp"

namespace maintbot {
namespace {

namespace fs = std::filesystem;

bool holds_data(const fs::path& dir) {
  std::error_code ec;
  return fs::is_directory(dir / "robots", ec) && fs::is_directory(dir / "scenarios", ec);
}

fs::path find_data_dir() {
  if (const char* env = std::getenv("MAINTBOT_DATA_DIR"); env != nullptr && *env != '\0') {
    std::error_code ec;
    if (!fs::is_directory(fs::path(env) / "robots", ec)) {
      throw InputError({env, 0, 0}, "MAINTBOT_DATA_DIR names no folder with robots/ in it");
    }
    return fs::absolute(env);
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "maintbot";
    if (holds_data(installed)) return installed;
    for (fs::path dir = exe.parent_path(); !dir.empty(); dir = dir.parent_path()) {
      if (holds_data(dir)) return dir;
      if (dir == dir.root_path()) break;
    }
  }
  throw InputError({}, "cannot find maintbot's data (scenarios/ and robots/): not in " +
                           (ec ? std::string("the folders above this program")
                               : (exe.parent_path().parent_path() / "share" / "maintbot").string() +
                                     " nor above " + exe.parent_path().string()) +
                           "; set MAINTBOT_DATA_DIR to the folder that holds them");
}

}  // namespace

fs::path data_dir() {
  // Found once: the executable does not move while it runs. An environment variable set later
  // (a test) is honoured because it is looked at first, each time.
  if (const char* env = std::getenv("MAINTBOT_DATA_DIR"); env != nullptr && *env != '\0') {
    return find_data_dir();
  }
  static const fs::path found = find_data_dir();
  return found;
}

fs::path default_arm_file() { return data_dir() / "robots" / "lwa4p" / "lwa4p.xml"; }

}  // namespace maintbot
