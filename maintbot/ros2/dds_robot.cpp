#include "maintbot/ros2/dds_robot.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <map>
#include <mutex>
#include <optional>
#include <thread>

#include "maintbot/core/error.hpp"
#include "maintbot/ros2/detail/messages.hpp"
#include "maintbot/ros2/detail/participant.hpp"
#include "maintbot/ros2/tool_messages.hpp"

namespace maintbot::ros2 {

using namespace detail;  // NOLINT(google-build-using-namespace): the module's own wire types
using Clock = std::chrono::steady_clock;

// What the listeners have taken off the wire, under one mutex; the newest sample of each
// state topic, older and equal stamps ignored.
struct DdsRobot::Wire {
  explicit Wire(const WireOptions& options)
      : info_inbox([this](StringMsg&& m) { keep([&] { info = std::move(m.data()); }); }),
        step_inbox([this](CellStepMsg&& m) {
          keep([&] {
            if (cell_step && m.step() <= cell_step->step()) {
              ++ignored;
              return;
            }
            cell_step = std::move(m);
          });
        }),
        joint_inbox([this](JointStateMsg&& m) {
          keep([&] {
            if (joints && !older(joints->header().stamp(), m.header().stamp())) {
              ++ignored;
              return;
            }
            joints = std::move(m);
          });
        }),
        wrench_inbox([this](WrenchMsg&& m) {
          keep([&] {
            if (wrench && !older(wrench->header().stamp(), m.header().stamp())) {
              ++ignored;
              return;
            }
            wrench = std::move(m);
          });
        }),
        tool_inbox([this](StringMsg&& m) { keep([&] { tool_results.push_back(m.data()); }); }),
        score_inbox([this](StringMsg&& m) { keep([&] { score = std::move(m.data()); }); }),
        operator_inbox([this](StringMsg&& m) {
          keep([&] {
            if (m.data() == "pause") {
              paused = true;
            } else if (m.data() == "resume") {
              paused = false;
            } else if (m.data() == "abort") {
              aborted = true;
            } else {
              ++ignored;
            }
          });
        }),
        participant(options, "maintbot_dds_robot_" + options.ns) {
    const auto name = [&](const char* t) { return topic_name(options, t); };
    velocity = participant.writer<VelocityType>(name(topics::kVelocityCommand), Qos::kReliable);
    step_request = participant.writer<StepRequestType>(name(topics::kStepRequest), Qos::kReliable);
    tool_command = participant.writer<StringType>(name(topics::kToolCommand), Qos::kReliable);
    score_request = participant.writer<StringType>(name(topics::kScoreRequest), Qos::kReliable);
    participant.reader<StringType>(name(topics::kCellInfo), Qos::kLatched, info_inbox);
    participant.reader<CellStepType>(name(topics::kCellStep), Qos::kReliable, step_inbox);
    participant.reader<JointStateType>(name(topics::kJointStates), Qos::kReliable, joint_inbox);
    participant.reader<WrenchType>(name(topics::kWrench), Qos::kReliable, wrench_inbox);
    participant.reader<StringType>(name(topics::kToolResult), Qos::kReliable, tool_inbox);
    participant.reader<StringType>(name(topics::kScore), Qos::kReliable, score_inbox);
    participant.reader<StringType>(name(topics::kOperator), Qos::kReliable, operator_inbox);
  }

  template <class F>
  void keep(F&& f) {
    {
      const std::lock_guard lock(mutex);
      f();
    }
    arrived.notify_all();
  }

  // Waits until `ready()` holds (under the lock), at most until `deadline`.
  template <class Ready>
  bool wait_until(Clock::time_point deadline, Ready&& ready) {
    std::unique_lock lock(mutex);
    return arrived.wait_until(lock, deadline, ready);
  }

  void send_velocity(const robot::VectorX& qd) {
    VelocityMsg m;
    std_msgs::msg::dds_::MultiArrayDimension_ dim;
    dim.label("joints");
    dim.size(static_cast<std::uint32_t>(qd.size()));
    dim.stride(static_cast<std::uint32_t>(qd.size()));
    m.layout().dim().push_back(dim);
    m.data(std::vector<double>(qd.data(), qd.data() + qd.size()));
    write(velocity, &m, "the joint velocity command");
    const std::lock_guard lock(mutex);
    ++velocity_commands;
  }

  void send_step_request(std::uint64_t step) {
    StepRequestMsg m;
    m.step(step);
    {
      const std::lock_guard lock(mutex);
      m.velocity_commands(velocity_commands);
    }
    write(step_request, &m, "the step request");
  }

  [[nodiscard]] bool writers_matched() const {
    return all_matched({velocity, step_request, tool_command, score_request});
  }

  Inbox<StringMsg> info_inbox;
  Inbox<CellStepMsg> step_inbox;
  Inbox<JointStateMsg> joint_inbox;
  Inbox<WrenchMsg> wrench_inbox;
  Inbox<StringMsg> tool_inbox;
  Inbox<StringMsg> score_inbox;
  Inbox<StringMsg> operator_inbox;
  dds::DataWriter* velocity = nullptr;
  dds::DataWriter* step_request = nullptr;
  dds::DataWriter* tool_command = nullptr;
  dds::DataWriter* score_request = nullptr;

  std::mutex mutex;
  std::condition_variable arrived;
  std::optional<std::string> info;
  std::optional<CellStepMsg> cell_step;
  std::optional<JointStateMsg> joints;
  std::optional<WrenchMsg> wrench;
  std::vector<std::string> tool_results;
  std::optional<std::string> score;
  std::uint64_t ignored = 0;
  std::uint64_t velocity_commands = 0;  // Float64MultiArray samples written
  std::uint64_t watchdog_stops = 0;
  bool paused = false;   // by the operator
  bool aborted = false;  // by the operator; for good
  // Last: destroyed first, so no listener runs into members already gone.
  Participant participant;
};

namespace {

Clock::time_point after(double seconds) {
  return Clock::now() +
         std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
}

}  // namespace

DdsRobot::DdsRobot(WireOptions options)
    : options_(std::move(options)), wire_(std::make_unique<Wire>(options_)) {
  // The cell: its latched info, then our writers matched with its readers.
  const Clock::time_point deadline = after(options_.discovery_timeout_s);
  if (!wire_->wait_until(deadline, [&] { return wire_->info.has_value(); })) {
    throw DeviceError(
        fmt::format("ros2: no maintbot cell on namespace '{}' (domain {}) within {:.0f} s; is "
                    "'maintbot serve-cell ... --namespace {}' running?",
                    options_.ns, options_.domain_id, options_.discovery_timeout_s, options_.ns));
  }
  try {
    const std::lock_guard lock(wire_->mutex);
    info_ = cell_info_from_json(nlohmann::json::parse(*wire_->info));
  } catch (const std::exception& e) {
    throw DeviceError(fmt::format("ros2: the cell's info is malformed: {}", e.what()));
  }
  while (!wire_->writers_matched()) {
    if (Clock::now() > deadline) {
      throw DeviceError(
          fmt::format("ros2: the cell on '{}' does not subscribe to our commands", options_.ns));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (options_.watchdog_s <= 0.0) options_.watchdog_s = info_.control_period_s;
  command_ = robot::VectorX::Zero(info_.chain->dof());
  // Its current state: asked for until all of it has come (its writers may match us late).
  while (true) {
    wire_->send_step_request(kSyncStep);
    const bool complete = wire_->wait_until(after(0.1), [&] {
      return wire_->cell_step && wire_->joints && wire_->wrench &&
             same(wire_->joints->header().stamp(), wire_->cell_step->joint_state_stamp()) &&
             same(wire_->wrench->header().stamp(), wire_->cell_step->wrench_stamp());
    });
    if (complete) {
      std::uint64_t step = 0;
      {
        const std::lock_guard lock(wire_->mutex);
        step = wire_->cell_step->step();
      }
      if (take_state(step)) break;
    }
    if (Clock::now() > deadline) {
      throw DeviceError(fmt::format("ros2: the cell on '{}' sends no state", options_.ns));
    }
  }
}

DdsRobot::~DdsRobot() = default;

const robot::Kinematics& DdsRobot::kinematics() const noexcept { return *info_.chain; }
std::span<const std::string> DdsRobot::component_names() const noexcept {
  return info_.component_names;
}
const robot::CameraIntrinsics& DdsRobot::camera_intrinsics() const noexcept {
  return info_.intrinsics;
}
double DdsRobot::control_period_s() const noexcept { return info_.control_period_s; }

void DdsRobot::read_joint_state(robot::JointState& out) const { out = state_; }

bool DdsRobot::read_camera(robot::CameraFrame& out) const {
  if (!has_camera_) return false;
  out = camera_;
  return true;
}

std::optional<robot::RgbdImage> DdsRobot::capture_rgbd() { return std::nullopt; }

robot::CommandResult DdsRobot::command_joint_velocity(const robot::VectorX& qd) noexcept {
  if (qd.size() != command_.size() || !qd.allFinite()) return robot::CommandResult::kRejected;
  command_ = qd;
  return robot::CommandResult::kAccepted;
}

robot::CommandResult DdsRobot::command_tool(const robot::ToolCommand& command) {
  const std::uint64_t id = ++tool_commands_;
  StringMsg m =
      string_message(nlohmann::json{{"id", id}, {"command", tool_command_to_json(command)}}.dump());
  write(wire_->tool_command, &m, "the tool command");
  std::optional<nlohmann::json> reply;
  const auto answered = [&] {
    for (const std::string& text : wire_->tool_results) {
      nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
      if (j.is_object() && j.value("id", std::uint64_t{0}) == id) {
        reply = std::move(j);
        return true;
      }
    }
    return false;
  };
  if (!wire_->wait_until(after(options_.reply_timeout_s), answered)) {
    throw DeviceError(
        fmt::format("ros2: the cell on '{}' did not answer tool command {} within "
                    "{:.0f} s (cell gone?)",
                    options_.ns, id, options_.reply_timeout_s));
  }
  {
    const std::lock_guard lock(wire_->mutex);
    wire_->tool_results.clear();
  }
  try {
    tool_ = tool_status_from_json(reply->at("status"));
    tool_json_.clear();
    return reply->at("result").get<std::string>() == "accepted" ? robot::CommandResult::kAccepted
                                                                : robot::CommandResult::kRejected;
  } catch (const std::exception& e) {
    throw DeviceError(fmt::format("ros2: malformed tool result: {}", e.what()));
  }
}

void DdsRobot::hold_while_paused() {
  bool stopped = false;
  while (true) {
    {
      const std::lock_guard lock(wire_->mutex);
      if (wire_->aborted) {
        throw DeviceError(fmt::format("ros2: aborted by the operator on {}",
                                      topic_name(options_, topics::kOperator)));
      }
      if (!wire_->paused) return;
    }
    if (!stopped) {
      wire_->send_velocity(robot::VectorX::Zero(command_.size()));
      stopped = true;
    }
    // Keeps the cell from taking the pause for a robot gone (it answers with its state again).
    wire_->send_step_request(kSyncStep);
    (void)wire_->wait_until(after(0.5), [&] { return wire_->aborted || !wire_->paused; });
  }
}

void DdsRobot::step() {
  hold_while_paused();
  wire_->send_velocity(command_);
  wire_->send_step_request(step_);
  const std::uint64_t next = step_ + 1;
  const Clock::time_point give_up = after(options_.reply_timeout_s);
  while (true) {
    const bool complete = wire_->wait_until(after(options_.watchdog_s), [&] {
      return wire_->cell_step && wire_->cell_step->step() >= next && wire_->joints &&
             wire_->wrench &&
             same(wire_->joints->header().stamp(), wire_->cell_step->joint_state_stamp()) &&
             same(wire_->wrench->header().stamp(), wire_->cell_step->wrench_stamp());
    });
    if (complete && take_state(next)) return;
    if (Clock::now() > give_up) {
      throw DeviceError(fmt::format(
          "ros2: the cell on '{}' sent no state for step {} within {:.0f} s (cell gone?)",
          options_.ns, next, options_.reply_timeout_s));
    }
    // Stale state: stop the arm until the state is back (a real arm holds the last command).
    wire_->send_velocity(robot::VectorX::Zero(command_.size()));
    const std::lock_guard lock(wire_->mutex);
    ++wire_->watchdog_stops;
  }
}

bool DdsRobot::take_state(std::uint64_t step) {
  const std::lock_guard lock(wire_->mutex);
  const CellStepMsg& s = *wire_->cell_step;
  if (s.step() != step) {
    throw DeviceError(fmt::format("ros2: the cell on '{}' skipped to step {} (expected {})",
                                  options_.ns, s.step(), step));
  }
  const JointStateMsg& j = *wire_->joints;
  const auto n = static_cast<std::size_t>(info_.chain->dof());
  if (j.position().size() != n || j.velocity().size() != n || j.effort().size() != n) {
    throw DeviceError(fmt::format("ros2: joint_states with {} positions for a {}-joint arm",
                                  j.position().size(), n));
  }
  const auto map = [](const std::vector<double>& v) {
    return Eigen::Map<const robot::VectorX>(v.data(), static_cast<Eigen::Index>(v.size()));
  };
  step_ = step;
  time_s_ = s.time_s();
  state_.time_s = s.time_s();
  state_.q = map(j.position());
  state_.qd = map(j.velocity());
  state_.tau = map(j.effort());
  const auto& w = wire_->wrench->wrench();
  wrench_ << w.force().x(), w.force().y(), w.force().z(), w.torque().x(), w.torque().y(),
      w.torque().z();
  wrench_time_s_ = s.wrench_time_s();
  if (s.tool_status() != tool_json_) {
    try {
      tool_ = tool_status_from_json(nlohmann::json::parse(s.tool_status()));
    } catch (const std::exception& e) {
      throw DeviceError(fmt::format("ros2: malformed tool status: {}", e.what()));
    }
    tool_json_ = s.tool_status();
  }
  has_camera_ = s.has_camera_frame();
  if (has_camera_) {
    camera_.time_s = s.camera_time_s();
    camera_.sequence = s.camera_sequence();
    camera_.X_WC = Pose::Identity();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 4; ++c) {
        camera_.X_WC.matrix()(r, c) = s.camera_pose()[static_cast<std::size_t>(4 * r + c)];
      }
    }
    camera_.points.clear();
    for (const auto& f : s.features()) {
      camera_.points.push_back(
          {f.component_index(), f.marker(), Eigen::Vector2d(f.u(), f.v()), f.depth()});
    }
  }
  return true;
}

nlohmann::json DdsRobot::request_score(const nlohmann::json& request) {
  StringMsg m = string_message(request.dump());
  write(wire_->score_request, &m, "the score request");
  if (!wire_->wait_until(after(options_.score_timeout_s),
                         [&] { return wire_->score.has_value(); })) {
    throw DeviceError(fmt::format("ros2: the cell on '{}' sent no score within {:.0f} s",
                                  options_.ns, options_.score_timeout_s));
  }
  const std::lock_guard lock(wire_->mutex);
  nlohmann::json score = nlohmann::json::parse(*wire_->score, nullptr, false);
  if (score.is_discarded()) throw DeviceError("ros2: the cell's score is not JSON");
  return score;
}

std::uint64_t DdsRobot::watchdog_stops() const noexcept {
  const std::lock_guard lock(wire_->mutex);
  return wire_->watchdog_stops;
}

std::uint64_t DdsRobot::ignored_samples() const noexcept {
  const std::lock_guard lock(wire_->mutex);
  return wire_->ignored;
}

bool DdsRobot::paused_by_operator() const noexcept {
  const std::lock_guard lock(wire_->mutex);
  return wire_->paused;
}

bool DdsRobot::aborted_by_operator() const noexcept {
  const std::lock_guard lock(wire_->mutex);
  return wire_->aborted;
}

}  // namespace maintbot::ros2
