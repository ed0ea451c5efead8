// Sample STEP files written once per test binary into a temporary folder, imported, written as a
// scenario and loaded back as the CLI would (the model's own loader), for the cad tests.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "maintbot/cad/import.hpp"
#include "maintbot/core/error.hpp"
#include "maintbot/cad/samples.hpp"
#include "maintbot/cad/scenario_writer.hpp"
#include "maintbot/model/loader.hpp"

namespace maintbot::cad::test {

// The folder of this test process, removed with everything in it when the process ends.
inline std::filesystem::path temp_dir() {
  struct Folder {
    std::filesystem::path path;
    ~Folder() {
      std::error_code ignored;
      std::filesystem::remove_all(path, ignored);
    }
  };
  static const Folder dir{[] {
    const auto d = std::filesystem::temp_directory_path() /
                   ("maintbot_cad_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }()};
  return dir.path;
}

inline std::filesystem::path sample_file(Sample sample, const std::string& name) {
  const std::filesystem::path file = temp_dir() / (name + ".step");
  if (!std::filesystem::exists(file)) write_sample_step(sample, file);
  return file;
}

struct Imported {
  ImportResult result;
  model::Assembly assembly;  // loaded from the written assembly.yaml
  std::filesystem::path dir;
};

inline Imported import_and_load(Sample sample, const std::string& name,
                                const ImportOptions& options = {}) {
  ImportResult result = import_cad(sample_file(sample, name), options);
  const std::filesystem::path dir = temp_dir() / (name + "_scenario");
  const ScenarioFiles files = write_scenario(result, dir);
  model::Assembly assembly = model::load_assembly(files.assembly);
  return {std::move(result), std::move(assembly), dir};
}

inline const ContactReport& measured(const ImportResult& r, const std::string& contact) {
  for (const ContactReport& c : r.report.contacts) {
    if (c.contact == contact) return c;
  }
  throw std::runtime_error("no contact " + contact);
}

inline std::size_t count_type(const model::Assembly& a, model::ContactType type) {
  std::size_t n = 0;
  for (const model::Contact& k : a.contacts()) n += k.type == type ? 1 : 0;
  return n;
}

// The message of the InputError importing `file` gives, which must name the file ("" and a
// failure when there is none).
inline std::string import_error(const std::filesystem::path& file) {
  try {
    static_cast<void>(import_cad(file));
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, file.string());
    return e.what();
  }
  ADD_FAILURE() << "no error for " << file;
  return {};
}

// `text` written to `name` in the tests' folder.
inline std::filesystem::path text_file(const std::string& name, const std::string& text) {
  const auto file = temp_dir() / name;
  std::ofstream(file) << text;
  return file;
}

}  // namespace maintbot::cad::test
