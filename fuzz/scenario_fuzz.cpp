// libFuzzer harness for the scenario loader as the CLI drives it: resolve_scenario, then
// load_assembly from the file it found. The input's first line is the scenario argument; the rest
// is written to scenarios/s/assembly.yaml inside a private temporary folder, whose scenarios/ is
// the search directory. An argument without '/' goes in as it is (the name form, "s"); one with
// '/' is taken relative to the temporary folder (the folder and file forms, "scenarios/s" and
// "scenarios/s/assembly.yaml"). Absolute arguments and ".." are skipped: the harness must not
// read the rest of the machine. The working directory is left alone, libFuzzer writes its corpus
// there.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "maintbot/core/error.hpp"
#include "maintbot/model/loader.hpp"

namespace fs = std::filesystem;

namespace {

// The private temporary folder, removed when the fuzzer exits normally.
class Workspace {
 public:
  Workspace() {
    std::string dir = (fs::temp_directory_path() / "maintbot-scenario-fuzz-XXXXXX").string();
    if (mkdtemp(dir.data()) == nullptr) std::abort();
    root_ = dir;
    fs::create_directories(root_ / "scenarios" / "s");
  }
  ~Workspace() {
    std::error_code ec;
    fs::remove_all(root_, ec);
  }
  Workspace(const Workspace&) = delete;
  Workspace& operator=(const Workspace&) = delete;

  [[nodiscard]] const fs::path& root() const { return root_; }

 private:
  fs::path root_;
};

bool stays_inside(std::string_view argument) {
  if (argument.empty() || argument.front() == '/') return false;
  if (argument.find('\0') != std::string_view::npos) return false;
  for (const fs::path& part : fs::path(std::string(argument))) {
    if (part == "..") return false;
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const Workspace workspace_dir;
  const fs::path& workspace = workspace_dir.root();
  static const std::vector<fs::path> search_dirs{workspace / "scenarios"};
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const std::size_t newline = input.find('\n');
  const std::string_view argument = input.substr(0, newline);
  const std::string_view yaml =
      newline == std::string_view::npos ? std::string_view{} : input.substr(newline + 1);
  if (!stays_inside(argument)) return 0;
  {
    std::ofstream out(workspace / "scenarios" / "s" / "assembly.yaml",
                      std::ios::binary | std::ios::trunc);
    out.write(yaml.data(), static_cast<std::streamsize>(yaml.size()));
  }
  const std::string resolved = argument.find('/') == std::string_view::npos
                                   ? std::string(argument)
                                   : (workspace / std::string(argument)).string();
  try {
    const fs::path file = maintbot::model::resolve_scenario(resolved, search_dirs);
    (void)maintbot::model::load_assembly(file);
  } catch (const maintbot::InputError&) {
  }
  return 0;
}
