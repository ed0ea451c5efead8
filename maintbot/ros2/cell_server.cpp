#include "maintbot/ros2/cell_server.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <optional>
#include <thread>
#include <variant>

#include "maintbot/core/error.hpp"
#include "maintbot/ros2/detail/frames.hpp"
#include "maintbot/ros2/detail/messages.hpp"
#include "maintbot/ros2/detail/participant.hpp"
#include "maintbot/ros2/tool_messages.hpp"

namespace maintbot::ros2 {

using namespace detail;  // NOLINT(google-build-using-namespace): the module's own wire types
using Clock = std::chrono::steady_clock;

namespace {

struct ToolRequest {
  std::string json;
};
struct ScoreRequest {
  std::string json;
};
using Request = std::variant<StepRequestMsg, ToolRequest, ScoreRequest>;

}  // namespace

// What the listeners take off the wire, queued in arrival order under one mutex; velocity
// commands are numbered as they come (reliable and in order from the one robot).
struct CellServer::Wire {
  explicit Wire(const WireOptions& options)
      : step_inbox([this](StepRequestMsg&& m) { push(std::move(m)); }),
        tool_inbox([this](StringMsg&& m) { push(ToolRequest{std::move(m.data())}); }),
        score_inbox([this](StringMsg&& m) { push(ScoreRequest{std::move(m.data())}); }),
        velocity_inbox([this](VelocityMsg&& m) {
          {
            const std::lock_guard lock(mutex);
            velocities.push_back(std::move(m.data()));
            ++velocities_received;
          }
          arrived.notify_all();
        }),
        participant(options, "maintbot_cell_" + options.ns) {
    const auto name = [&](const char* t) { return topic_name(options, t); };
    info = participant.writer<StringType>(name(topics::kCellInfo), Qos::kLatched);
    cell_step = participant.writer<CellStepType>(name(topics::kCellStep), Qos::kReliable);
    joints = participant.writer<JointStateType>(name(topics::kJointStates), Qos::kReliable);
    wrench = participant.writer<WrenchType>(name(topics::kWrench), Qos::kReliable);
    tool_result = participant.writer<StringType>(name(topics::kToolResult), Qos::kReliable);
    score = participant.writer<StringType>(name(topics::kScore), Qos::kReliable);
    clock = participant.writer<ClockType>(topics::kClock, Qos::kReliable);
    camera_info = participant.writer<CameraInfoType>(name(topics::kCameraInfo), Qos::kSensorData);
    tf = participant.writer<TfType>(topics::kTf, Qos::kReliable);
    tf_static = participant.writer<TfType>(topics::kTfStatic, Qos::kLatched);
    participant.reader<StepRequestType>(name(topics::kStepRequest), Qos::kReliable, step_inbox);
    participant.reader<StringType>(name(topics::kToolCommand), Qos::kReliable, tool_inbox);
    participant.reader<StringType>(name(topics::kScoreRequest), Qos::kReliable, score_inbox);
    participant.reader<VelocityType>(name(topics::kVelocityCommand), Qos::kReliable,
                                     velocity_inbox);
  }

  void push(Request r) {
    {
      const std::lock_guard lock(mutex);
      requests.push_back(std::move(r));
    }
    arrived.notify_all();
  }

  // The robot's readers of our state: matched before we answer its first request.
  [[nodiscard]] bool writers_matched() const {
    return all_matched({cell_step, joints, wrench, tool_result, score});
  }

  Inbox<StepRequestMsg> step_inbox;
  Inbox<StringMsg> tool_inbox;
  Inbox<StringMsg> score_inbox;
  Inbox<VelocityMsg> velocity_inbox;
  dds::DataWriter* info = nullptr;
  dds::DataWriter* cell_step = nullptr;
  dds::DataWriter* joints = nullptr;
  dds::DataWriter* wrench = nullptr;
  dds::DataWriter* tool_result = nullptr;
  dds::DataWriter* score = nullptr;
  dds::DataWriter* clock = nullptr;
  dds::DataWriter* camera_info = nullptr;
  dds::DataWriter* tf = nullptr;
  dds::DataWriter* tf_static = nullptr;

  std::mutex mutex;
  std::condition_variable arrived;
  std::deque<Request> requests;
  std::deque<std::vector<double>> velocities;  // numbers velocities_used + 1 ...
  std::uint64_t velocities_received = 0;
  std::uint64_t velocities_used = 0;  // the commands before the front of `velocities`
  // Last: destroyed first, so no listener runs into members already gone.
  Participant participant;
};

CellServer::CellServer(robot::RobotInterface& robot, const CellInfo& info,
                       const WireOptions& options)
    : robot_(robot), options_(options), wire_(std::make_unique<Wire>(options_)) {
  StringMsg m = string_message(cell_info_to_json(info).dump());
  write(wire_->info, &m, "the cell info");
  if (info.chain) {
    chain_.emplace(*info.chain);
    TfMsg frames = static_frames(*chain_);
    write(wire_->tf_static, &frames, "tf_static");
  }
  intrinsics_ = info.intrinsics;
  // The camera's rate: 20 Hz of simulated time.
  camera_every_ = std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(std::llround(0.05 / info.control_period_s)));
}

CellServer::~CellServer() = default;

void CellServer::publish_state() {
  const double t = robot_.time_s();
  const Stamp stamp = to_stamp(t);
  robot_.read_joint_state(state_);
  JointStateMsg j;
  j.header().stamp(stamp);
  const auto* chain = dynamic_cast<const robot::SerialChain*>(&robot_.kinematics());
  for (int i = 0; i < state_.q.size(); ++i) {
    j.name().push_back(chain != nullptr ? chain->joints()[static_cast<std::size_t>(i)].name
                                        : fmt::format("joint_{}", i + 1));
  }
  j.position(std::vector<double>(state_.q.data(), state_.q.data() + state_.q.size()));
  j.velocity(std::vector<double>(state_.qd.data(), state_.qd.data() + state_.qd.size()));
  j.effort(std::vector<double>(state_.tau.data(), state_.tau.data() + state_.tau.size()));
  write(wire_->joints, &j, "joint_states");

  const Wrench F = robot_.wrist_wrench();
  const double wrench_time = robot_.wrist_wrench_time_s();
  WrenchMsg w;
  w.header().stamp(to_stamp(wrench_time));
  w.header().frame_id("ft_sensor");
  w.wrench().force().x(F[0]);
  w.wrench().force().y(F[1]);
  w.wrench().force().z(F[2]);
  w.wrench().torque().x(F[3]);
  w.wrench().torque().y(F[4]);
  w.wrench().torque().z(F[5]);
  write(wire_->wrench, &w, "the wrench");

  CellStepMsg s;
  s.step(steps_);
  s.time_s(t);
  s.joint_state_stamp(stamp);
  s.wrench_time_s(wrench_time);
  s.wrench_stamp(w.header().stamp());
  s.tool_status(tool_status_to_json(robot_.tool_status()).dump());
  s.has_camera_frame(robot_.read_camera(camera_));
  if (s.has_camera_frame()) {
    s.camera_sequence(camera_.sequence);
    s.camera_time_s(camera_.time_s);
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 4; ++c) {
        s.camera_pose()[static_cast<std::size_t>(4 * r + c)] = camera_.X_WC.matrix()(r, c);
      }
    }
    for (const robot::ImagePoint& p : camera_.points) {
      maintbot_msgs::msg::dds_::ImageFeature_ f;
      f.component_index(p.component);
      f.marker(p.marker);
      f.u(p.uv.x());
      f.v(p.uv.y());
      f.depth(p.depth_m);
      s.features().push_back(f);
    }
  }
  write(wire_->cell_step, &s, "the cell step");

  ClockMsg clock;
  clock.clock(stamp);
  write(wire_->clock, &clock, "the clock");
  if (steps_ % camera_every_ == 0) {
    CameraInfoMsg K = camera_info(intrinsics_, stamp);
    write(wire_->camera_info, &K, "the camera info");
    if (chain_) {
      TfMsg frames = moving_frames(*chain_, state_.q, robot_.tool_status().X_FT, stamp);
      write(wire_->tf, &frames, "tf");
    }
  }
}

void CellServer::serve(const std::function<nlohmann::json(const nlohmann::json&)>& score,
                       double first_contact_timeout_s) {
  bool contact = false;
  const auto timeout = [&] {
    const double s = contact ? options_.reply_timeout_s : first_contact_timeout_s;
    return s > 0.0
               ? Clock::now() +
                     std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s))
               : Clock::time_point::max();
  };
  while (true) {
    std::optional<Request> request;
    {
      std::unique_lock lock(wire_->mutex);
      if (!wire_->arrived.wait_until(lock, timeout(), [&] { return !wire_->requests.empty(); })) {
        throw DeviceError(
            contact ? fmt::format("ros2: the robot on '{}' went silent for {:.0f} s (robot gone?)",
                                  options_.ns, options_.reply_timeout_s)
                    : fmt::format("ros2: no robot connected to '{}' within {:.0f} s", options_.ns,
                                  first_contact_timeout_s));
      }
      request = std::move(wire_->requests.front());
      wire_->requests.pop_front();
    }
    if (!contact) {
      contact = true;
      const Clock::time_point deadline = timeout();
      while (!wire_->writers_matched()) {
        if (Clock::now() > deadline) {
          throw DeviceError("ros2: the robot does not subscribe to the cell's state");
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
    }
    if (auto* step = std::get_if<StepRequestMsg>(&*request)) {
      if (step->step() == kSyncStep) {
        publish_state();
        continue;
      }
      if (step->step() != steps_) {
        spdlog::debug("ros2 cell: ignored a request for step {} at step {}", step->step(), steps_);
        continue;
      }
      std::vector<double> qd;
      {
        std::unique_lock lock(wire_->mutex);
        if (!wire_->arrived.wait_until(lock, timeout(), [&] {
              return wire_->velocities_received >= step->velocity_commands();
            })) {
          throw DeviceError(fmt::format("ros2: velocity command {} of step {} never came",
                                        step->velocity_commands(), steps_));
        }
        while (wire_->velocities_used + 1 < step->velocity_commands()) {
          wire_->velocities.pop_front();
          ++wire_->velocities_used;
        }
        if (step->velocity_commands() > wire_->velocities_used) {
          qd = std::move(wire_->velocities.front());
          wire_->velocities.pop_front();
          ++wire_->velocities_used;
        }
      }
      if (!qd.empty()) {
        (void)robot_.command_joint_velocity(
            Eigen::Map<const robot::VectorX>(qd.data(), static_cast<Eigen::Index>(qd.size())));
      }
      robot_.step();
      ++steps_;
      publish_state();
    } else if (auto* tool = std::get_if<ToolRequest>(&*request)) {
      nlohmann::json reply;
      try {
        const nlohmann::json j = nlohmann::json::parse(tool->json);
        reply["id"] = j.at("id");
        const robot::CommandResult r = robot_.command_tool(tool_command_from_json(j.at("command")));
        reply["result"] = r == robot::CommandResult::kAccepted ? "accepted" : "rejected";
      } catch (const std::exception& e) {
        spdlog::warn("ros2 cell: malformed tool command rejected: {}", e.what());
        reply["result"] = "rejected";
      }
      reply["status"] = tool_status_to_json(robot_.tool_status());
      StringMsg m = string_message(reply.dump());
      write(wire_->tool_result, &m, "the tool result");
    } else if (auto* s = std::get_if<ScoreRequest>(&*request)) {
      const nlohmann::json j = nlohmann::json::parse(s->json, nullptr, false);
      StringMsg m = string_message(score(j).dump());
      write(wire_->score, &m, "the score");
      // The score is the session's last word and the process ends after it: a reliable sample
      // still unacknowledged when the writer goes is lost (a loaded machine lost it). Wait until
      // the robot has it, or the reply time-out.
      if (!wait_acknowledged(wire_->score, options_.reply_timeout_s)) {
        spdlog::warn("ros2 cell: the robot did not acknowledge the score within {:.0f} s",
                     options_.reply_timeout_s);
      }
      return;
    }
  }
}

}  // namespace maintbot::ros2
