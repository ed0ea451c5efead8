// DdsRobot and CellServer over real DDS on loopback (intra-process delivery off, so every sample
// is serialized as between two processes). Each test has its own DDS domain, so parallel test
// processes do not hear each other.
#include "maintbot/ros2/dds_robot.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <mutex>
#include <thread>

#include "maintbot/core/error.hpp"
#include "maintbot/ros2/cell_server.hpp"
#include "maintbot/ros2/detail/frames.hpp"
#include "maintbot/ros2/detail/messages.hpp"
#include "maintbot/ros2/detail/participant.hpp"
#include "maintbot/ros2/test/fake_cell.hpp"

namespace maintbot::ros2 {
namespace {

using testing::FakeArm;

WireOptions wire(int domain) {
  WireOptions o;
  o.ns = "test_cell";
  o.domain_id = domain;
  o.discovery_timeout_s = 10.0;
  o.reply_timeout_s = 2.0;
  return o;
}

// The fake arm served from a thread until the robot asks for its score (or the wire fails).
class ServedArm {
 public:
  explicit ServedArm(const WireOptions& options) {
    CellInfo info = describe_cell(arm);
    info.scenario = "fake";
    info.tool_offsets_X_KT = {Pose::Identity()};
    server = std::make_unique<CellServer>(arm, info, options);
    thread = std::thread([this] {
      try {
        server->serve([](const nlohmann::json& request) {
          return nlohmann::json{{"echo", request}, {"score", 1.0}};
        });
      } catch (const DeviceError&) {
        failed = true;
      }
    });
  }
  ~ServedArm() { stop(); }
  void stop() {
    if (thread.joinable()) thread.join();
    server.reset();
  }

  FakeArm arm;
  std::unique_ptr<CellServer> server;
  std::thread thread;
  std::atomic<bool> failed{false};
};

TEST(DdsRobot, MirrorsTheCellStepForStepWithTheSameNumbers) {
  const WireOptions options = wire(101);
  ServedArm cell(options);
  DdsRobot robot(options);
  EXPECT_EQ(robot.cell().scenario, "fake");
  EXPECT_EQ(robot.kinematics().dof(), 2);
  EXPECT_DOUBLE_EQ(robot.control_period_s(), FakeArm::kDt);
  ASSERT_EQ(robot.component_names().size(), 2U);
  EXPECT_EQ(robot.component_names()[1], "block");
  EXPECT_DOUBLE_EQ(robot.camera_intrinsics().fx, 500.0);

  // 200 steps at qd = (0.5, -0.25) rad/s: q = qd t exactly as the cell integrates it.
  const robot::VectorX qd = (robot::VectorX(2) << 0.5, -0.25).finished();
  ASSERT_EQ(robot.command_joint_velocity(qd), robot::CommandResult::kAccepted);
  EXPECT_EQ(robot.command_joint_velocity(robot::VectorX::Constant(2, NAN)),
            robot::CommandResult::kRejected);
  for (int k = 0; k < 200; ++k) robot.step();
  robot::JointState state;
  robot.read_joint_state(state);
  EXPECT_EQ(state.q, cell.arm.q());  // bit for bit: doubles cross the wire unchanged
  EXPECT_NEAR(state.q[0], 0.5 * 0.2, 1e-12);
  EXPECT_NEAR(state.q[1], -0.25 * 0.2, 1e-12);
  EXPECT_EQ(state.qd, qd);
  EXPECT_DOUBLE_EQ(state.tau[0], 1.0);
  EXPECT_DOUBLE_EQ(robot.time_s(), cell.arm.time_s());
  EXPECT_DOUBLE_EQ(robot.wrist_wrench()[2], 10.0 + cell.arm.time_s());
  EXPECT_DOUBLE_EQ(robot.wrist_wrench_time_s(), cell.arm.time_s());
  EXPECT_NEAR(
      robot.tcp_pose().translation().x(),
      cell.arm.kinematics().forward(cell.arm.q(), robot::ArmFrame::kFlange).translation().x(),
      1e-15);
  robot::CameraFrame frame;
  ASSERT_TRUE(robot.read_camera(frame));
  EXPECT_EQ(frame.sequence, 200U);
  ASSERT_EQ(frame.points.size(), 1U);
  EXPECT_EQ(frame.points[0].marker, 2);
  EXPECT_DOUBLE_EQ(frame.points[0].uv.y(), 200.25);
  EXPECT_DOUBLE_EQ(frame.X_WC.translation().z(), 0.3);

  // A tool command is answered before it returns, with the cell's status.
  EXPECT_EQ(robot.command_tool(robot::tool_command(robot::ToolAction::kAttach, "gripper")),
            robot::CommandResult::kAccepted);
  EXPECT_EQ(robot.tool_status().mounted_tool, "gripper");
  EXPECT_DOUBLE_EQ(robot.tool_status().X_FT.translation().z(), 0.12);
  EXPECT_EQ(robot.command_tool(robot::tool_command(robot::ToolAction::kTurn)),
            robot::CommandResult::kRejected);

  const nlohmann::json score = robot.request_score({{"trial", 3}});
  EXPECT_EQ(score.at("echo").at("trial"), 3);
  cell.stop();
  EXPECT_FALSE(cell.failed);
}

// What a ROS 2 user sees beside the state: CameraInfo at 20 Hz of simulated time with the
// intrinsics as K and P, the fixed frames on tf_static (latched) and the flange on tf at the
// pose forward kinematics gives.
TEST(CellServer, PublishesCameraInfoAndTfInRos2Frames) {
  const WireOptions options = wire(106);
  ServedArm cell(options);
  std::mutex mutex;
  std::vector<detail::CameraInfoMsg> infos;
  std::vector<detail::TfMsg> fixed, moving;
  detail::Inbox<detail::CameraInfoMsg> info_inbox([&](detail::CameraInfoMsg&& m) {
    const std::lock_guard lock(mutex);
    infos.push_back(std::move(m));
  });
  detail::Inbox<detail::TfMsg> static_inbox([&](detail::TfMsg&& m) {
    const std::lock_guard lock(mutex);
    fixed.push_back(std::move(m));
  });
  detail::Inbox<detail::TfMsg> tf_inbox([&](detail::TfMsg&& m) {
    const std::lock_guard lock(mutex);
    moving.push_back(std::move(m));
  });
  detail::Participant probe(options, "probe");
  probe.reader<detail::CameraInfoType>(topic_name(options, topics::kCameraInfo),
                                       detail::Qos::kSensorData, info_inbox);
  probe.reader<detail::TfType>(topics::kTfStatic, detail::Qos::kLatched, static_inbox);
  probe.reader<detail::TfType>(topics::kTf, detail::Qos::kReliable, tf_inbox);
  DdsRobot robot(options);
  ASSERT_EQ(robot.command_joint_velocity((robot::VectorX(2) << 1.0, -1.0).finished()),
            robot::CommandResult::kAccepted);
  const auto seconds = [](const detail::Stamp& s) { return s.sec() + 1e-9 * s.nanosec(); };
  const auto all_seen = [&] {
    const std::lock_guard lock(mutex);
    return !infos.empty() && !fixed.empty() && !moving.empty() &&
           seconds(moving.back().transforms()[0].header().stamp()) > 0.0;
  };
  // 50 steps (50 ms) between samples, until the probe has matched and heard them.
  for (int k = 0; k < 40 && !all_seen(); ++k) {
    for (int i = 0; i < 50; ++i) robot.step();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_TRUE(all_seen());
  const std::lock_guard lock(mutex);
  ASSERT_FALSE(infos.empty());
  const detail::CameraInfoMsg& K = infos.back();
  EXPECT_EQ(K.header().frame_id(), detail::kCameraFrame);
  EXPECT_EQ(K.width(), 640U);
  EXPECT_DOUBLE_EQ(K.k()[0], 500.0);
  EXPECT_DOUBLE_EQ(K.k()[2], 320.0);
  EXPECT_DOUBLE_EQ(K.p()[6], 240.0);  // P = [K | 0], row 2 column 3
  ASSERT_EQ(fixed.size(), 1U);
  ASSERT_EQ(fixed[0].transforms().size(), 3U);
  EXPECT_EQ(fixed[0].transforms()[0].header().frame_id(), detail::kWorldFrame);
  EXPECT_EQ(fixed[0].transforms()[0].child_frame_id(), detail::kBaseFrame);
  EXPECT_EQ(fixed[0].transforms()[2].child_frame_id(), detail::kCameraFrame);
  const auto& flange = moving.back().transforms()[0];
  EXPECT_EQ(flange.child_frame_id(), detail::kFlangeFrame);
  // At time t, q = (t, -t): the planar 2R flange at (0.35 cos t + 0.305, 0.35 sin t), sampled
  // every 50 ms.
  const double t = seconds(flange.header().stamp());
  EXPECT_NEAR(std::fmod(t + 1e-9, 0.05), 0.0, 1e-8);
  EXPECT_NEAR(flange.transform().translation().x(), 0.35 * std::cos(t) + 0.305, 1e-9);
  EXPECT_NEAR(flange.transform().translation().y(), 0.35 * std::sin(t), 1e-9);
  (void)robot.request_score({});
}

// The operator: a paused robot's step() waits with the arm stopped and the cell's time standing
// still; after "resume" it takes exactly one control period; "abort" is a DeviceError.
TEST(DdsRobot, TheOperatorPausesResumesAndAborts) {
  const WireOptions options = wire(107);
  ServedArm cell(options);
  DdsRobot robot(options);
  detail::Participant console(options, "operator");
  auto* say = console.writer<detail::StringType>(topic_name(options, topics::kOperator),
                                                 detail::Qos::kReliable);
  for (int i = 0; i < 500 && !detail::all_matched({say}); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_TRUE(detail::all_matched({say}));
  const auto tell = [&](const std::string& what) {
    detail::StringMsg m = detail::string_message(what);
    detail::write(say, &m, "operator");
  };
  ASSERT_EQ(robot.command_joint_velocity((robot::VectorX(2) << 1.0, 0.0).finished()),
            robot::CommandResult::kAccepted);
  robot.step();
  tell("pause");
  for (int i = 0; i < 500 && !robot.paused_by_operator(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_TRUE(robot.paused_by_operator());
  std::atomic<bool> stepped{false};
  std::thread stepping([&] {
    robot.step();
    stepped = true;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(700));  // longer than the keep-alive
  EXPECT_FALSE(stepped.load());
  EXPECT_DOUBLE_EQ(cell.arm.time_s(), FakeArm::kDt);  // the cell did not step while paused
  tell("resume");
  stepping.join();
  EXPECT_DOUBLE_EQ(robot.time_s(), 2 * FakeArm::kDt);
  robot::JointState state;
  robot.read_joint_state(state);
  EXPECT_NEAR(state.q[0], 2 * FakeArm::kDt, 1e-15);  // the pause's zero never reached a step
  tell("abort");
  for (int i = 0; i < 500 && !robot.aborted_by_operator(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  try {
    robot.step();
    FAIL() << "an aborted robot stepped";
  } catch (const DeviceError& e) {
    EXPECT_NE(std::string(e.what()).find("aborted by the operator"), std::string::npos);
  }
  (void)robot.request_score({});
}

TEST(DdsRobot, NoCellOnTheNamespaceIsADeviceErrorNotAHang) {
  WireOptions options = wire(102);
  options.discovery_timeout_s = 1.0;
  EXPECT_THROW(DdsRobot robot(options), DeviceError);
}

// Stale state: with the cell's step held, the next velocity command on the wire after the
// step's own is zero (the watchdog fires after one control period without state).
TEST(DdsRobot, StaleStateMakesTheWatchdogCommandZeroVelocity) {
  const WireOptions options = wire(103);
  ServedArm cell(options);
  DdsRobot robot(options);
  std::mutex mutex;
  std::vector<std::vector<double>> seen;
  detail::Inbox<detail::VelocityMsg> inbox([&](detail::VelocityMsg&& m) {
    const std::lock_guard lock(mutex);
    seen.push_back(m.data());
  });
  detail::Participant probe(options, "probe");
  probe.reader<detail::VelocityType>(topic_name(options, topics::kVelocityCommand),
                                     detail::Qos::kReliable, inbox);
  const robot::VectorX qd = (robot::VectorX(2) << 1.0, 1.0).finished();
  ASSERT_EQ(robot.command_joint_velocity(qd), robot::CommandResult::kAccepted);
  int steps = 0;
  const auto probe_has_seen = [&] {
    const std::lock_guard lock(mutex);
    return !seen.empty();
  };
  while (steps < 20000 && !probe_has_seen()) {  // until the probe has matched the robot
    robot.step();
    ++steps;
  }
  ASSERT_TRUE(probe_has_seen());
  cell.arm.hold = true;
  std::thread release([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    cell.arm.hold = false;
  });
  robot.step();  // waits through the stall, then gets its state
  ++steps;
  release.join();
  EXPECT_GT(robot.watchdog_stops(), 0U);
  {
    const std::lock_guard lock(mutex);
    // The stalled step's command (1, 1) is the last non-zero one; what follows it is zero.
    std::size_t last = seen.size();
    for (std::size_t k = 0; k < seen.size(); ++k) {
      if (seen[k] == std::vector<double>{1.0, 1.0}) last = k;
    }
    ASSERT_LT(last + 1, seen.size());
    for (std::size_t k = last + 1; k < seen.size(); ++k) {
      EXPECT_EQ(seen[k], (std::vector<double>{0.0, 0.0}));
    }
  }
  // The cell applied the steps' commands, not the watchdog's zeros: q = steps dt at 1 rad/s.
  robot::JointState state;
  robot.read_joint_state(state);
  EXPECT_NEAR(state.q[0], steps * FakeArm::kDt, 1e-12);
  (void)robot.request_score({});
}

// Duplicates and reordering: joint states with an old or the current stamp, and a cell step
// already taken, from a second writer, are ignored; the robot keeps the cell's numbers.
TEST(DdsRobot, DuplicateAndOutOfOrderSamplesAreIgnored) {
  const WireOptions options = wire(104);
  ServedArm cell(options);
  DdsRobot robot(options);
  for (int k = 0; k < 10; ++k) robot.step();
  detail::Participant intruder(options, "intruder");
  auto* joints = intruder.writer<detail::JointStateType>(topic_name(options, topics::kJointStates),
                                                         detail::Qos::kReliable);
  auto* steps = intruder.writer<detail::CellStepType>(topic_name(options, topics::kCellStep),
                                                      detail::Qos::kReliable);
  for (int i = 0; i < 500 && !detail::all_matched({joints, steps}); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_TRUE(detail::all_matched({joints, steps}));
  const std::uint64_t before = robot.ignored_samples();
  for (const double t : {0.005, 0.010}) {  // older than the newest, and a duplicate of it
    detail::JointStateMsg m;
    m.header().stamp(detail::to_stamp(t));
    m.position({9.0, 9.0});
    m.velocity({9.0, 9.0});
    m.effort({9.0, 9.0});
    detail::write(joints, &m, "joint state");
  }
  detail::CellStepMsg old;
  old.step(3);
  detail::write(steps, &old, "cell step");
  for (int i = 0; i < 200 && robot.ignored_samples() < before + 3; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_EQ(robot.ignored_samples(), before + 3);
  robot.step();
  robot::JointState state;
  robot.read_joint_state(state);
  EXPECT_EQ(state.q, cell.arm.q());
  EXPECT_DOUBLE_EQ(robot.time_s(), 11 * FakeArm::kDt);
  (void)robot.request_score({});
}

// A cell that is gone (its server destroyed) makes the next step a DeviceError within the
// reply timeout, never a hang; the robot's watchdog meanwhile commands zero velocity.
TEST(DdsRobot, ADroppedCellIsADeviceErrorWithinTheReplyTimeout) {
  WireOptions options = wire(105);
  options.reply_timeout_s = 1.0;
  auto cell = std::make_unique<ServedArm>(options);
  DdsRobot robot(options);
  robot.step();
  (void)robot.request_score({});  // ends the session; the server returns
  cell.reset();
  try {
    robot.step();
    FAIL() << "step() returned without a cell";
  } catch (const DeviceError& e) {
    EXPECT_NE(std::string(e.what()).find("cell gone"), std::string::npos) << e.what();
  }
  EXPECT_GT(robot.watchdog_stops(), 0U);
}

}  // namespace
}  // namespace maintbot::ros2
