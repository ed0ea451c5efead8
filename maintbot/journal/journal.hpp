// The execution journal (issue #9, "Nothing lost"): one SQLite file per trial, in WAL mode with
// synchronous=FULL, that records what the trial was built from (the run header) and every skill
// primitive's start and end with the world state after it, committed before the next primitive
// starts. Because the simulated cell dies with the process, each end also carries the cell's
// snapshot and the executor's carried state, so that `maintbot resume` finds the physical world
// standing where it was, as a real cell would be. Schema and guarantees: docs/journal.md.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "maintbot/core/error.hpp"
#include "maintbot/experiments/trial.hpp"
#include "maintbot/model/assembly.hpp"

namespace maintbot::journal {

inline constexpr std::string_view kFormat = "maintbot-journal";
// 2: the run header carries perception's observations and record, a primitive's end the
// transfer path queries so far.
inline constexpr int kSchemaVersion = 2;

// A journal that cannot be created, read or continued. The message names the file and why.
class JournalError : public ScenarioError {
 public:
  JournalError(const std::filesystem::path& path, const std::string& why);
};

// What the caller of a trial knows and the trial does not.
struct JournalContext {
  std::filesystem::path scenario;  // the assembly.yaml the trial's prior was loaded from
  std::uint64_t campaign_seed = 1;
  int trials_per_scenario = 1;
};

// A journal read to be continued: what it recorded and where the run left off.
struct ResumePoint {
  JournalContext context;
  experiments::TrialOptions options;
  experiments::TrialResume resume;
  std::string interrupted;  // the primitive the process was killed in ("" between primitives)
};

// How far a journal's run has got, read without disturbing its writer (for monitors and tests).
struct JournalProgress {
  bool started = false;  // the run header is written
  int primitives_started = 0;
  int primitives_ended = 0;
  std::string world;  // JSON of the world state after the last ended primitive ("" before one)
  bool finished = false;
  std::string result;  // the trial's record (report.json's trial shape) once finished
};
// Throws JournalError when the file is missing or not a maintbot journal.
[[nodiscard]] JournalProgress read_progress(const std::filesystem::path& path);

class Journal final : public experiments::TrialJournal {
 public:
  // A new journal at `path`; refuses a path that exists.
  [[nodiscard]] static std::unique_ptr<Journal> create(const std::filesystem::path& path,
                                                       JournalContext context,
                                                       const model::Assembly& prior);
  // Reads a journal to continue it: the file must exist, be a maintbot journal of this schema
  // version, hold a run header, not be finished, and its scenario and arm files must be the ones
  // it was written with.
  [[nodiscard]] static ResumePoint read(const std::filesystem::path& path);
  // Opens the journal `point` was read from to record the rest of the run.
  [[nodiscard]] static std::unique_ptr<Journal> resume(const std::filesystem::path& path,
                                                       const ResumePoint& point,
                                                       const model::Assembly& prior);
  ~Journal() override;

  void begin(const experiments::TrialStart& start) override;
  void primitive_started(experiments::TrialStage stage, const skills::ApStart& start) override;
  void primitive_ended(experiments::TrialStage stage, const skills::ApRecord& record,
                       const skills::WorldState& world,
                       const experiments::TrialCheckpoint& checkpoint) override;
  void resumed(const skills::WorldState& world) override;
  void finished(const experiments::TrialRecord& record) override;

 private:
  struct Impl;
  explicit Journal(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace maintbot::journal
