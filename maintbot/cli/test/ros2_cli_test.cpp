// Issue 24 end to end: `maintbot serve-cell` in a child process, `maintbot run --robot ros2:NS`
// in this one, over Fast DDS on loopback (two processes, so every sample crosses the UDP
// transport). The run over the wire must give the in-process run's success and times (within
// 1 %; the lockstep makes them equal), and a cell killed mid-run must end the run as a device
// failure within seconds. Each test process has its own namespace and DDS domain.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "maintbot/cli/test/cli_test_support.hpp"

extern char** environ;

namespace maintbot::cli {
namespace {

namespace fs = std::filesystem;

// The serve-cell child: started with the given arguments, always stopped (SIGKILL) and reaped.
class ServedCell {
 public:
  explicit ServedCell(const std::vector<std::string>& args, const fs::path& log) {
    std::vector<std::string> argv{MAINTBOT_EXE, "serve-cell"};
    argv.insert(argv.end(), args.begin(), args.end());
    std::vector<char*> c_argv;
    for (std::string& a : argv) c_argv.push_back(a.data());
    c_argv.push_back(nullptr);
    posix_spawn_file_actions_t files;
    posix_spawn_file_actions_init(&files);
    posix_spawn_file_actions_addopen(&files, STDOUT_FILENO, (log.string() + ".out").c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&files, STDERR_FILENO, (log.string() + ".err").c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (posix_spawn(&pid_, MAINTBOT_EXE, &files, nullptr, c_argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&files);
  }
  ~ServedCell() { kill_now(); }
  [[nodiscard]] bool started() const { return pid_ > 0; }
  void kill_now() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGKILL);
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
  }
  // The child's exit code once it has ended by itself (-1: killed or still running after 30 s).
  int wait_exit() {
    for (int i = 0; i < 300 && pid_ > 0; ++i) {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return -1;
  }

 private:
  pid_t pid_ = -1;
};

class Ros2Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("maintbot_ros2_cli_test_" + std::to_string(getpid()));
    fs::create_directories(dir_);
    // A domain and a namespace of this test process only.
    setenv("ROS_DOMAIN_ID", std::to_string(120 + getpid() % 100).c_str(), 1);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string ns(const std::string& what) const { return what + "_" + std::to_string(getpid()); }
  fs::path dir_;
};

nlohmann::json only_trial(const test::Result& r) {
  const nlohmann::json report = nlohmann::json::parse(r.out);
  return report.at("scenarios").at("peg_in_hole").at("trials").at(0);
}

// Over the wire and in-process, seeds 1 and 2: the same success, t_exe and time per mode within
// 1 % (the lockstep on simulated time makes them equal to the bit here, but for t_compute, the
// wall time of planning, taken out of t_exe and t_n), the same final state.
TEST_F(Ros2Cli, PegInHoleOverDdsMatchesTheInProcessRun) {
  for (const std::string seed : {"1", "2"}) {
    const std::string name = ns("peg" + seed);
    ServedCell cell({"peg_in_hole", "--namespace", name, "--seed", seed, "--wait", "120", "--json"},
                    dir_ / ("cell" + seed));
    ASSERT_TRUE(cell.started());
    const std::vector<std::string> common{
        "run",          "peg_in_hole", "--trials",   "1",    "--seed", seed,
        "--perception", "noise_model", "--progress", "none", "--json"};
    std::vector<std::string> over_dds = common;
    over_dds.insert(over_dds.end(),
                    {"--robot", "ros2:" + name, "--out", (dir_ / ("dds" + seed)).string()});
    const test::Result dds = test::run(over_dds);
    ASSERT_EQ(dds.code, 0) << dds.err << "\ncell: "
                           << test::read_text(dir_ / ("cell" + seed + ".err"));
    EXPECT_EQ(cell.wait_exit(), 0) << test::read_text(dir_ / ("cell" + seed + ".err"));
    std::vector<std::string> in_process = common;
    in_process.insert(in_process.end(), {"--out", (dir_ / ("local" + seed)).string()});
    const test::Result local = test::run(in_process);
    ASSERT_EQ(local.code, 0) << local.err;

    const nlohmann::json a = only_trial(local);
    const nlohmann::json b = only_trial(dds);
    EXPECT_EQ(b["success"], a["success"]);
    const auto robot_clock = [](const nlohmann::json& t, const char* key) {
      const double c = std::string(key) == "t_exe" || std::string(key) == "t_n"
                           ? t["t_compute"].get<double>()
                           : 0.0;
      return t[key].get<double>() - c;
    };
    const double t_exe = robot_clock(a, "t_exe");
    for (const char* key : {"t_exe", "t_path", "t_vsc", "t_ftc", "t_n", "t_lower_bound"}) {
      EXPECT_NEAR(robot_clock(b, key), robot_clock(a, key), 0.01 * t_exe)
          << key << " seed " << seed;
    }
    EXPECT_GT(t_exe, 1.0);
    // t_compute is planning and path queries here (the noise model renders nothing): below t_n.
    EXPECT_GT(a["t_compute"].get<double>(), 0.0);
    EXPECT_LE(a["t_compute"].get<double>(), a["t_n"].get<double>());
    EXPECT_EQ(b["mp_count"], a["mp_count"]);
    EXPECT_EQ(b["final_state"], a["final_state"]);  // scored by the cell against its truth
    // The cell stepped once per control millisecond the run asked for: its simulated time is
    // t_exe less t_compute but for the time t_n books without stepping.
    const nlohmann::json served =
        nlohmann::json::parse(test::read_text(dir_ / ("cell" + seed + ".out")));
    EXPECT_LE(served["sim_time_s"].get<double>(), robot_clock(b, "t_exe") + 1e-9);
    EXPECT_GE(served["sim_time_s"].get<double>(), 0.99 * robot_clock(b, "t_exe"));
    EXPECT_EQ(served["steps"].get<std::int64_t>(),
              std::llround(served["sim_time_s"].get<double>() / 0.001));
  }
}

// The cell process killed mid-run: the run ends within the reply timeout as a device failure
// (exit 1, the report says why), never a hang.
TEST_F(Ros2Cli, ACellKilledMidRunIsADeviceFailure) {
  const std::string name = ns("killed");
  ServedCell cell({"peg_in_hole", "--namespace", name, "--wait", "120"}, dir_ / "cell");
  ASSERT_TRUE(cell.started());
  std::thread killer([&] {
    std::this_thread::sleep_for(std::chrono::seconds(4));
    cell.kill_now();
  });
  const test::Result r =
      test::run({"run", "peg_in_hole", "--trials", "1", "--perception", "noise_model", "--progress",
                 "none", "--json", "--robot", "ros2:" + name, "--out", (dir_ / "out").string()});
  killer.join();
  EXPECT_EQ(r.code, 1) << r.err;
  const nlohmann::json t = only_trial(r);
  EXPECT_FALSE(t["success"].get<bool>());
  EXPECT_EQ(t["failure_cause"], "device");
  EXPECT_NE(t["reason"].get<std::string>().find("cell gone"), std::string::npos) << t["reason"];
}

TEST_F(Ros2Cli, WhatCannotCrossTheWireIsBadInput) {
  const auto code = [&](std::vector<std::string> extra) {
    std::vector<std::string> args{"run", "peg_in_hole", "--trials",
                                  "1",   "--out",       (dir_ / "bad").string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return test::run(args).code;
  };
  EXPECT_EQ(code({"--robot", "ros2:x"}), 2);  // rendered perception: no depth frames over DDS
  EXPECT_EQ(code({"--robot", "ros2:x", "--perception", "noise_model", "--faults", "cam_out"}), 2);
  EXPECT_EQ(code({"--robot", "ros2:"}), 2);  // (a bare NAME is an arm now: issue 20)
  EXPECT_EQ(code({"--robot", "ros2:a/b", "--perception", "noise_model"}), 2);
  EXPECT_EQ(test::run({"serve-cell", "no_such_scenario"}).code, 2);
}

}  // namespace
}  // namespace maintbot::cli
