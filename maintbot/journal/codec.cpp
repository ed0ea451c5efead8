#include "maintbot/journal/codec.hpp"

#include <array>
#include <string_view>

namespace maintbot::journal {
namespace {

using nlohmann::json;

constexpr std::array<std::string_view, 5> kStatusNames{"in_place", "held", "stored", "loose",
                                                       "absent"};
constexpr std::array<std::string_view, 4> kSourceNames{"prior", "perceived", "verified",
                                                       "predefined"};

json optional_index(const std::optional<std::size_t>& i) { return i ? json(*i) : json(nullptr); }

std::optional<std::size_t> index_from(const json& j) {
  if (j.is_null()) return std::nullopt;
  return j.get<std::size_t>();
}

json wrench_json(const Wrench& F) {
  json out = json::array();
  for (int k = 0; k < 6; ++k) out.push_back(F[k]);
  return out;
}

}  // namespace

json pose_to_json(const Pose& X) {
  json out = json::array();
  for (int k = 0; k < 3; ++k) out.push_back(X.translation()[k]);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out.push_back(X.linear()(r, c));
  }
  return out;
}

Pose pose_from_json(const json& j) {
  if (!j.is_array() || j.size() != 12) throw std::invalid_argument("a pose needs 12 numbers");
  Pose X = Pose::Identity();
  std::size_t next = 0;
  for (int k = 0; k < 3; ++k) X.translation()[k] = j.at(next++).get<double>();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = j.at(next++).get<double>();
  }
  return X;
}

json world_to_json(const skills::WorldState& world, const model::Assembly& assembly) {
  const skills::RobotState& robot = world.robot;
  json objects = json::array();
  for (std::size_t i = 0; i < world.objects.size(); ++i) {
    const skills::ObjectState& o = world.objects[i];
    objects.push_back({{"component", i < assembly.components().size() ? assembly.component(i).name
                                                                      : std::string("?")},
                       {"status", kStatusNames.at(static_cast<std::size_t>(o.status))},
                       {"source", kSourceNames.at(static_cast<std::size_t>(o.source))},
                       {"X_WC", pose_to_json(o.X_WC)}});
  }
  return {{"robot",
           {{"mounted_tool", optional_index(robot.mounted_tool)},
            {"held_object", optional_index(robot.held_object)},
            {"X_WT", pose_to_json(robot.X_WT)},
            {"X_TO", pose_to_json(robot.X_TO)}}},
          {"objects", objects},
          {"X_look_correction", pose_to_json(world.X_look_correction)}};
}

json result_to_json(const skills::ApResult& r) {
  return {{"outcome", skills::to_string(r.outcome)},
          {"signal", skills::to_string(r.signal)},
          {"detail", r.detail},
          {"times", {r.times.path, r.times.vsc, r.times.ftc, r.times.idle}},
          {"X_WT", pose_to_json(r.X_WT)},
          {"mounted_tool", optional_index(r.mounted_tool)},
          {"held_object", optional_index(r.held_object)},
          {"X_WC_observed", r.X_WC_observed ? pose_to_json(*r.X_WC_observed) : json(nullptr)},
          {"process_done", r.process_done},
          {"look_s", r.look_s}};
}

skills::ApResult result_from_json(const json& j) {
  skills::ApResult r;
  r.outcome = enum_from_string(j.at("outcome").get<std::string>(), skills::ApOutcome::kTimeout);
  r.signal = enum_from_string(j.at("signal").get<std::string>(), skills::ApResult::Signal::kNoPath);
  r.detail = j.at("detail").get<std::string>();
  const json& t = j.at("times");
  r.times = {t.at(0).get<double>(), t.at(1).get<double>(), t.at(2).get<double>(),
             t.at(3).get<double>()};
  r.X_WT = pose_from_json(j.at("X_WT"));
  r.mounted_tool = index_from(j.at("mounted_tool"));
  r.held_object = index_from(j.at("held_object"));
  if (!j.at("X_WC_observed").is_null()) r.X_WC_observed = pose_from_json(j.at("X_WC_observed"));
  r.process_done = j.at("process_done").get<bool>();
  r.look_s = j.at("look_s").get<double>();
  return r;
}

json executor_to_json(const execution::RobotExecutor::CarriedState& s) {
  return {{"phi", s.phi},
          {"turned", s.turned},
          {"in_contact", s.in_contact},
          {"ft_bias", wrench_json(s.ft_bias)},
          {"ft_bias_samples", s.ft_bias_samples}};
}

execution::RobotExecutor::CarriedState executor_from_json(const json& j) {
  execution::RobotExecutor::CarriedState s;
  s.phi = j.at("phi").get<double>();
  s.turned = j.at("turned").get<double>();
  s.in_contact = j.at("in_contact").get<bool>();
  const json& F = j.at("ft_bias");
  for (int k = 0; k < 6; ++k) s.ft_bias[k] = F.at(static_cast<std::size_t>(k)).get<double>();
  s.ft_bias_samples = j.at("ft_bias_samples").get<int>();
  return s;
}

// Every field of TrialOptions is journaled: a resume rebuilds the trial from them. A field added
// to the struct changes its size and stops the build here until it is added below.
static_assert(sizeof(experiments::TrialOptions) == 272,
              "TrialOptions changed: journal the new field in options_to_json/options_from_json");

json options_to_json(const experiments::TrialOptions& o) {
  json obstacles = json::array();
  for (const execution::KnownBox& b : o.obstacles) {
    obstacles.push_back(
        {{"X_WB", pose_to_json(b.X_WB)}, {"size", {b.size.x(), b.size.y(), b.size.z()}}});
  }
  json faults = json::array();
  for (const experiments::FaultSpec& f : o.faults) {
    faults.push_back({{"kind", experiments::to_string(f.kind)}, {"component", f.component}});
  }
  return {{"profile", o.profile},
          {"seed", o.seed},
          {"index", o.index},
          {"arm_mjcf", o.arm_mjcf},
          {"ft_noise", o.ft_noise},
          {"pixel_noise", o.pixel_noise},
          {"perception", experiments::to_string(o.perception)},
          {"depth_noise", o.depth_noise},
          {"localization_noise", o.localization_noise},
          {"localization_angle_noise", o.localization_angle_noise},
          {"transfers", execution::to_string(o.transfers)},
          {"variant", o.variant},
          {"obstacles", obstacles},
          {"execute", o.execute},
          {"position_tolerance", o.position_tolerance},
          {"angle_tolerance", o.angle_tolerance},
          {"randomize", o.randomize},
          {"faults", faults},
          {"record_replay", o.record_replay},
          {"guard_no_progress_s", o.guard.no_progress_s},
          {"guard_wall_s", o.guard.wall_s}};
}

experiments::TrialOptions options_from_json(const json& j) {
  experiments::TrialOptions o;
  o.profile = j.at("profile").get<std::string>();
  o.seed = j.at("seed").get<std::uint64_t>();
  o.index = j.at("index").get<int>();
  o.arm_mjcf = j.at("arm_mjcf").get<std::string>();
  o.ft_noise = j.at("ft_noise").get<double>();
  o.pixel_noise = j.at("pixel_noise").get<double>();
  o.perception = experiments::parse_perception_mode(j.at("perception").get<std::string>());
  o.depth_noise = j.at("depth_noise").get<double>();
  o.localization_noise = j.at("localization_noise").get<double>();
  o.localization_angle_noise = j.at("localization_angle_noise").get<double>();
  o.transfers = execution::parse_transfer_method(j.at("transfers").get<std::string>());
  o.variant = j.at("variant").get<std::string>();
  for (const json& b : j.at("obstacles")) {
    execution::KnownBox box;
    box.X_WB = pose_from_json(b.at("X_WB"));
    const json& size = b.at("size");
    box.size =
        Vector3(size.at(0).get<double>(), size.at(1).get<double>(), size.at(2).get<double>());
    o.obstacles.push_back(box);
  }
  o.execute = j.at("execute").get<bool>();
  // Journals written before replays existed did not record.
  o.record_replay = j.value("record_replay", false);
  // Journals written before the trial guard have its defaults.
  o.guard.no_progress_s = j.value("guard_no_progress_s", o.guard.no_progress_s);
  o.guard.wall_s = j.value("guard_wall_s", o.guard.wall_s);
  o.position_tolerance = j.at("position_tolerance").get<double>();
  o.angle_tolerance = j.at("angle_tolerance").get<double>();
  o.randomize = j.at("randomize").get<bool>();
  // Journals before issue 9's faults have no such key. A faulted trial is never journaled (the
  // injector's state is not in the journal), so one that says otherwise cannot be resumed.
  if (j.contains("faults") && !j.at("faults").empty()) {
    throw experiments::ResumeError(
        "the journal records injected faults; a faulted trial cannot "
        "be resumed");
  }
  return o;
}

json observations_to_json(const std::vector<perception::Observation>& observations) {
  json out = json::array();
  for (const perception::Observation& o : observations) {
    out.push_back({{"component", o.component},
                   {"name", o.name},
                   {"status", perception::to_string(o.status)},
                   {"X_WC", pose_to_json(o.X_WC)},
                   {"X_WC_prior", pose_to_json(o.X_WC_prior)},
                   {"rms_m", o.rms_m},
                   {"inlier_fraction", o.inlier_fraction},
                   {"expected_samples", o.expected_samples},
                   {"correspondences", o.correspondences},
                   {"iterations", o.iterations}});
  }
  return out;
}

std::vector<perception::Observation> observations_from_json(const json& j) {
  std::vector<perception::Observation> out;
  for (const json& e : j) {
    perception::Observation o;
    o.component = e.at("component").get<std::size_t>();
    o.name = e.at("name").get<std::string>();
    o.status = enum_from_string(e.at("status").get<std::string>(),
                                perception::ComponentStatus::kUnobserved);
    o.X_WC = pose_from_json(e.at("X_WC"));
    o.X_WC_prior = pose_from_json(e.at("X_WC_prior"));
    o.rms_m = e.at("rms_m").get<double>();
    o.inlier_fraction = e.at("inlier_fraction").get<double>();
    o.expected_samples = e.at("expected_samples").get<std::size_t>();
    o.correspondences = e.at("correspondences").get<std::size_t>();
    o.iterations = e.at("iterations").get<int>();
    out.push_back(std::move(o));
  }
  return out;
}

json perception_to_json(const experiments::PerceptionRecord& r) {
  return {{"method", r.method},         {"frames", r.frames},
          {"coverage", r.coverage},     {"motion_time_s", r.motion_time_s},
          {"compute_ms", r.compute_ms}, {"localization_ms", r.localization_ms}};
}

experiments::PerceptionRecord perception_from_json(const json& j) {
  experiments::PerceptionRecord r;
  r.method = j.at("method").get<std::string>();
  r.frames = j.at("frames").get<int>();
  r.coverage = j.at("coverage").get<double>();
  r.motion_time_s = j.at("motion_time_s").get<double>();
  r.compute_ms = j.at("compute_ms").get<double>();
  r.localization_ms = j.at("localization_ms").get<double>();
  return r;
}

json paths_to_json(const std::vector<execution::PathQuery>& queries) {
  json out = json::array();
  for (const execution::PathQuery& q : queries) {
    out.push_back({{"method", q.method},
                   {"success", q.success},
                   {"reason", q.reason},
                   {"planning_time_ms", q.planning_time_ms},
                   {"collision_checks", q.collision_checks},
                   {"duration_s", q.duration_s}});
  }
  return out;
}

std::vector<execution::PathQuery> paths_from_json(const json& j) {
  std::vector<execution::PathQuery> out;
  for (const json& e : j) {
    execution::PathQuery q;
    q.method = e.at("method").get<std::string>();
    q.success = e.at("success").get<bool>();
    q.reason = e.at("reason").get<std::string>();
    q.planning_time_ms = e.at("planning_time_ms").get<double>();
    q.collision_checks = e.at("collision_checks").get<std::size_t>();
    q.duration_s = e.at("duration_s").get<double>();
    out.push_back(std::move(q));
  }
  return out;
}

json plan_to_json(const planning::Plan& plan, const model::Assembly& assembly) {
  json steps = json::array();
  for (const planning::PlanStep& s : plan.steps) {
    steps.push_back({planning::to_string(s.mp), assembly.component(s.component).name,
                     model::to_string(s.tool), s.direction_W.x(), s.direction_W.y(),
                     s.direction_W.z(), s.travel, s.clear_travel, s.pitch,
                     planning::to_string(s.sdof)});
  }
  return {
      {"sense", planning::to_string(plan.sense)},
      {"columns",
       {"mp", "component", "tool", "dx", "dy", "dz", "travel", "clear_travel", "pitch", "sdof"}},
      {"steps", steps}};
}

}  // namespace maintbot::journal
