// Issue #9, "Nothing lost": a journaled `maintbot run` killed with SIGKILL at random points and
// continued with `maintbot resume` ends in the same final state and with the same success or
// failure as the uninterrupted run. The invariant is exact: the simulation is deterministic and
// the journal restores it bit for bit, so the resumed report equals the uninterrupted one in every
// field but the two wall-clock measurements (wall_time_s, planning_time_ms), and the interpreter's
// final world state in the journal is the same JSON text.
//
// The runs are child processes of the built binary (fork/exec), killed when their journal shows k
// committed journal events (a primitive's start or end), k drawn from a seeded generator over the
// uninterrupted run's events. The first resumed run is killed once more before it finishes.
// MAINTBOT_RESUME_KILLS (default 3) and MAINTBOT_RESUME_SEED (default 9) raise the count or
// change the points.
#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "maintbot/cli/commands.hpp"
#include "maintbot/journal/journal.hpp"
#include "maintbot/report/read.hpp"

namespace maintbot::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Starts the maintbot binary with `args`, its stdout and stderr into the given files.
pid_t spawn(const std::vector<std::string>& args, const fs::path& out, const fs::path& err) {
  std::vector<std::string> argv_strings{MAINTBOT_EXE};
  argv_strings.insert(argv_strings.end(), args.begin(), args.end());
  const pid_t pid = fork();
  if (pid != 0) return pid;
  const int out_fd = open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const int err_fd = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (out_fd < 0 || err_fd < 0) _exit(126);
  dup2(out_fd, STDOUT_FILENO);
  dup2(err_fd, STDERR_FILENO);
  std::vector<char*> argv;
  for (std::string& s : argv_strings) argv.push_back(s.data());
  argv.push_back(nullptr);
  execv(argv[0], argv.data());
  _exit(127);
}

// The exit code, or -signal when the process was killed.
int wait_for(pid_t pid) {
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) return -1000;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

// Committed journal events (a primitive's start or end); -1 before the run header is written.
int events(const fs::path& journal) {
  try {
    const journal::JournalProgress p = journal::read_progress(journal);
    return p.started ? p.primitives_started + p.primitives_ended : -1;
  } catch (const ScenarioError&) {
    return -1;  // not created, or its schema not committed yet
  }
}

// Kills `pid` once its journal has at least `k` events; returns the events it had when killed,
// or -1 when the process finished first.
int kill_at(pid_t pid, const fs::path& journal, int k) {
  while (events(journal) < k) {
    if (waitpid(pid, nullptr, WNOHANG) == pid) return -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  kill(pid, SIGKILL);
  EXPECT_EQ(wait_for(pid), -SIGKILL);
  return events(journal);
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// report.json without what measures the process rather than the task.
json task_report(const fs::path& dir) {
  json report = report::without_wall_times(json::parse(read_file(dir / "report.json")));
  for (auto& [name, scenario] : report["scenarios"].items()) {
    // The safety monitor watches the live part of a run: a resumed run's does not see the
    // killed process's cycles.
    for (json& trial : scenario["trials"]) trial.erase("safety");
  }
  return report;
}

int env_int(const char* name, int fallback) {
  const char* value = std::getenv(name);
  return value != nullptr ? std::atoi(value) : fallback;
}

TEST(ResumeCli, RunKilledAtRandomPointsAndResumedEndsAsTheUninterruptedRun) {
  // One folder per test process: two builds running this test at once must not share journals.
  const fs::path dir =
      fs::temp_directory_path() / ("maintbot_resume_cli_test." + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  // peg_in_hole seed 3 gets through the disassembly and into the assembly (24 primitives).
  const std::vector<std::string> run{"run", "peg_in_hole", "--trials", "1",     "--seed",
                                     "3",   "--profile",   "fast",     "--json"};
  const auto with = [](std::vector<std::string> a, const std::vector<std::string>& more) {
    a.insert(a.end(), more.begin(), more.end());
    return a;
  };

  const fs::path ref_journal = dir / "reference.sqlite";
  const int ref_code = wait_for(spawn(with(run, {"--journal", ref_journal, "--out", dir / "ref"}),
                                      dir / "ref.out", dir / "ref.err"));
  ASSERT_TRUE(ref_code == kSuccess || ref_code == kTaskFailed) << read_file(dir / "ref.err");
  const journal::JournalProgress reference = journal::read_progress(ref_journal);
  ASSERT_TRUE(reference.finished);
  ASSERT_EQ(reference.primitives_started, reference.primitives_ended);
  const int total = 2 * reference.primitives_ended;
  ASSERT_GT(total, 10);
  const json ref_report = task_report(dir / "ref");
  const json ref_trial = ref_report["scenarios"]["peg_in_hole"]["trials"][0];

  std::mt19937 rng(static_cast<std::uint32_t>(env_int("MAINTBOT_RESUME_SEED", 9)));
  const int kills = env_int("MAINTBOT_RESUME_KILLS", 3);
  for (int i = 0; i < kills; ++i) {
    const int k = std::uniform_int_distribution<int>(0, total - 1)(rng);
    SCOPED_TRACE("kill " + std::to_string(i) + " at " + std::to_string(k) + " of " +
                 std::to_string(total) + " journal events");
    const fs::path journal = dir / ("killed_" + std::to_string(i) + ".sqlite");
    const fs::path tag = dir / std::to_string(i);
    const int killed_at = kill_at(spawn(with(run, {"--journal", journal, "--out", tag / "never"}),
                                        tag.string() + ".run.out", tag.string() + ".run.err"),
                                  journal, k);
    ASSERT_GE(killed_at, k) << "the run finished before its kill point";
    std::cout << "[          ] kill " << i << ": at " << killed_at << " of " << total
              << " journal events\n";
    const std::vector<std::string> resume{"resume", journal.string(), "--out", tag / "out",
                                          "--json"};
    if (i == 0) {
      // The resumed process is killed too, halfway through what was left.
      const int again = killed_at + (total - killed_at) / 2;
      const int killed_again = kill_at(
          spawn(resume, tag.string() + ".resume0.out", tag.string() + ".resume0.err"), journal,
          again + 1);  // the resume's own resumption row does not count; its primitives do
      if (killed_again >= 0) {
        std::cout << "[          ] kill " << i << ": resumed run killed again at " << killed_again
                  << " journal events\n";
      }
    }
    const std::string last = tag.string() + (journal::read_progress(journal).finished
                                                 ? ".resume0"  // it finished before the kill
                                                 : ".resume");
    if (last == tag.string() + ".resume") {
      const int code = wait_for(spawn(resume, last + ".out", last + ".err"));
      ASSERT_EQ(code, ref_code) << read_file(last + ".err");
    }

    const json report = task_report(tag / "out");
    const json trial = report["scenarios"]["peg_in_hole"]["trials"][0];
    EXPECT_EQ(trial["success"], ref_trial["success"]);
    ASSERT_EQ(trial["final_state"].size(), ref_trial["final_state"].size());
    for (std::size_t c = 0; c < trial["final_state"].size(); ++c) {
      const json& got = trial["final_state"][c];
      const json& want = ref_trial["final_state"][c];
      EXPECT_EQ(got["component"], want["component"]);
      EXPECT_NEAR(got["position_error"].get<double>(), want["position_error"].get<double>(),
                  1e-4);  // 0.1 mm
      EXPECT_EQ(got["within_tolerance"], want["within_tolerance"]);
    }
    // Deterministic simulation: not only within 0.1 mm, the same report to the bit.
    EXPECT_TRUE(report == ref_report) << json::diff(ref_report, report).dump().substr(0, 2000);
    EXPECT_EQ(json::parse(read_file(last + ".out")),
              json::parse(read_file(tag / "out" / "report.json")));
    const journal::JournalProgress resumed = journal::read_progress(journal);
    EXPECT_TRUE(resumed.finished);
    EXPECT_EQ(resumed.primitives_ended, reference.primitives_ended);
    EXPECT_TRUE(resumed.world == reference.world) << "the interpreter's final world state";
  }
  if (!::testing::Test::HasFailure()) fs::remove_all(dir);  // kept for a look when it failed
}

// Issue 23: a journaled campaign (two trials, both workers busy) killed half-way through its
// first trial and run again with --resume continues each trial from its journal, or takes the
// record of one that finished, and reports what the uninterrupted campaign reported.
TEST(ResumeCli, ACampaignKilledMidTrialAndRunAgainWithResumeEndsAsTheUninterruptedOne) {
  const fs::path dir =
      fs::temp_directory_path() / ("maintbot_resume_campaign_test." + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "ref_journals");
  fs::create_directories(dir / "journals");
  const std::vector<std::string> run{"run",          "peg_in_hole", "--trials",     "2",
                                     "--seed",       "3",           "--perception", "noise_model",
                                     "--path-planner", "straight",  "--progress",   "lines"};
  const auto with = [](std::vector<std::string> a, const std::vector<std::string>& more) {
    a.insert(a.end(), more.begin(), more.end());
    return a;
  };
  const int ref_code = wait_for(spawn(with(run, {"--journal", dir / "ref_journals", "--out",
                                                 dir / "ref"}),
                                      dir / "ref.out", dir / "ref.err"));
  ASSERT_TRUE(ref_code == kSuccess || ref_code == kTaskFailed) << read_file(dir / "ref.err");
  const journal::JournalProgress first =
      journal::read_progress(dir / "ref_journals" / "peg_in_hole-0.sqlite");
  ASSERT_TRUE(first.finished);
  const int half = first.primitives_ended;  // of its 2 × ended events: the middle of trial 0

  const fs::path out = dir / "out";
  const int killed_at =
      kill_at(spawn(with(run, {"--journal", dir / "journals", "--out", out}), dir / "run.out",
                    dir / "run.err"),
              dir / "journals" / "peg_in_hole-0.sqlite", half);
  ASSERT_GE(killed_at, half) << "the campaign finished before its kill point";
  EXPECT_FALSE(fs::exists(out / "trials" / "peg_in_hole.none.0.json"));

  const int code = wait_for(spawn(with(run, {"--journal", dir / "journals", "--out", out,
                                             "--resume"}),
                                  dir / "resume.out", dir / "resume.err"));
  ASSERT_EQ(code, ref_code) << read_file(dir / "resume.err");
  const json ref = task_report(dir / "ref");
  const json resumed = task_report(out);
  EXPECT_TRUE(resumed == ref) << json::diff(ref, resumed).dump().substr(0, 2000);
  EXPECT_TRUE(journal::read_progress(dir / "journals" / "peg_in_hole-0.sqlite").finished);
  if (!::testing::Test::HasFailure()) fs::remove_all(dir);
}

TEST(ResumeCli, BadJournalsExitTwoNamingTheFile) {
  const fs::path dir =
      fs::temp_directory_path() / ("maintbot_resume_cli_bad." + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ostringstream out, err;
  const fs::path missing = dir / "missing.sqlite";
  EXPECT_EQ(run_cli({"resume", missing.string()}, out, err), kBadInput);
  EXPECT_THAT(err.str(), ::testing::HasSubstr("journal '" + missing.string() + "': no such file"));
  const fs::path text = dir / "text.sqlite";
  std::ofstream(text) << "not a journal\n";
  err.str("");
  EXPECT_EQ(run_cli({"resume", text.string()}, out, err), kBadInput);
  EXPECT_THAT(err.str(), ::testing::HasSubstr("not a maintbot journal"));
  EXPECT_TRUE(out.str().empty());
  if (!::testing::Test::HasFailure()) fs::remove_all(dir);
}

}  // namespace
}  // namespace maintbot::cli
