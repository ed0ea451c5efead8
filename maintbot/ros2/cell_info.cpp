#include "maintbot/ros2/cell_info.hpp"

#include <fmt/format.h>

#include "maintbot/core/error.hpp"
#include "maintbot/ros2/tool_messages.hpp"

namespace maintbot::ros2 {
namespace {

nlohmann::json vector_to_json(const robot::VectorX& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

const nlohmann::json& at(const nlohmann::json& j, const char* name) {
  if (!j.is_object() || !j.contains(name)) {
    throw InputError({}, fmt::format("cell info: missing '{}'", name), name);
  }
  return j.at(name);
}

template <class T>
T get(const nlohmann::json& j, const char* name) {
  try {
    return at(j, name).get<T>();
  } catch (const nlohmann::json::exception&) {
    throw InputError({}, fmt::format("cell info: '{}' has the wrong type", name), name);
  }
}

robot::VectorX vector_from_json(const nlohmann::json& j, const char* name) {
  const auto v = get<std::vector<double>>(j, name);
  return Eigen::Map<const robot::VectorX>(v.data(), static_cast<Eigen::Index>(v.size()));
}

}  // namespace

CellInfo describe_cell(const robot::RobotInterface& robot) {
  CellInfo info;
  info.control_period_s = robot.control_period_s();
  info.component_names.assign(robot.component_names().begin(), robot.component_names().end());
  info.intrinsics = robot.camera_intrinsics();
  const auto* chain = dynamic_cast<const robot::SerialChain*>(&robot.kinematics());
  if (chain == nullptr) throw ScenarioError("ros2: the served robot's kinematics is not a chain");
  info.chain.emplace(*chain);
  for (const robot::ChainJoint& j : chain->joints()) info.joint_names.push_back(j.name);
  return info;
}

nlohmann::json cell_info_to_json(const CellInfo& info) {
  nlohmann::json j;
  j["scenario"] = info.scenario;
  j["seed"] = info.seed;
  j["trial"] = info.trial;
  j["profile"] = info.profile;
  j["perception"] = info.perception;
  j["control_period_s"] = info.control_period_s;
  j["joint_names"] = info.joint_names;
  j["component_names"] = info.component_names;
  const robot::CameraIntrinsics& K = info.intrinsics;
  j["intrinsics"] = {{"fx", K.fx}, {"fy", K.fy},       {"cx", K.cx},
                     {"cy", K.cy}, {"width", K.width}, {"height", K.height}};
  if (info.chain) {
    const robot::SerialChain& c = *info.chain;
    nlohmann::json joints = nlohmann::json::array();
    for (const robot::ChainJoint& joint : c.joints()) {
      joints.push_back({{"name", joint.name},
                        {"X_PJ", pose_to_json(joint.X_PJ)},
                        {"axis_J", {joint.axis_J.x(), joint.axis_J.y(), joint.axis_J.z()}},
                        {"prismatic", joint.type == robot::JointType::kPrismatic}});
    }
    j["chain"] = {
        {"X_WB", pose_to_json(c.base())},
        {"joints", joints},
        {"lower", vector_to_json(c.limits().lower)},
        {"upper", vector_to_json(c.limits().upper)},
        {"velocity", vector_to_json(c.limits().velocity)},
        {"effort", vector_to_json(c.limits().effort)},
        {"acceleration", vector_to_json(c.limits().acceleration)},
        {"X_LFlange", pose_to_json(c.frame_on_last_link(robot::ArmFrame::kFlange))},
        {"X_LCamera", pose_to_json(c.frame_on_last_link(robot::ArmFrame::kCamera))},
        {"X_LForceTorque", pose_to_json(c.frame_on_last_link(robot::ArmFrame::kForceTorque))}};
  }
  j["tool_offsets_X_KT"] = nlohmann::json::array();
  for (const Pose& X : info.tool_offsets_X_KT) j["tool_offsets_X_KT"].push_back(pose_to_json(X));
  return j;
}

CellInfo cell_info_from_json(const nlohmann::json& j) {
  CellInfo info;
  info.scenario = get<std::string>(j, "scenario");
  info.seed = get<std::uint64_t>(j, "seed");
  info.trial = get<int>(j, "trial");
  info.profile = get<std::string>(j, "profile");
  info.perception = get<std::string>(j, "perception");
  info.control_period_s = get<double>(j, "control_period_s");
  if (!(info.control_period_s > 0.0)) {
    throw InputError({}, "cell info: control_period_s must be positive", "control_period_s");
  }
  info.joint_names = get<std::vector<std::string>>(j, "joint_names");
  info.component_names = get<std::vector<std::string>>(j, "component_names");
  const nlohmann::json& K = at(j, "intrinsics");
  info.intrinsics = {get<double>(K, "fx"), get<double>(K, "fy"), get<double>(K, "cx"),
                     get<double>(K, "cy"), get<int>(K, "width"), get<int>(K, "height")};
  const nlohmann::json& c = at(j, "chain");
  std::vector<robot::ChainJoint> joints;
  for (const nlohmann::json& joint : at(c, "joints")) {
    robot::ChainJoint cj;
    cj.name = get<std::string>(joint, "name");
    cj.X_PJ = pose_from_json(at(joint, "X_PJ"));
    const auto axis = get<std::vector<double>>(joint, "axis_J");
    if (axis.size() != 3) throw InputError({}, "cell info: axis_J needs 3 numbers", "axis_J");
    cj.axis_J = Vector3(axis[0], axis[1], axis[2]);
    cj.type =
        get<bool>(joint, "prismatic") ? robot::JointType::kPrismatic : robot::JointType::kRevolute;
    joints.push_back(cj);
  }
  robot::JointLimits limits{vector_from_json(c, "lower"), vector_from_json(c, "upper"),
                            vector_from_json(c, "velocity"), vector_from_json(c, "effort"),
                            vector_from_json(c, "acceleration")};
  info.chain.emplace(pose_from_json(at(c, "X_WB")), std::move(joints), std::move(limits),
                     pose_from_json(at(c, "X_LFlange")), pose_from_json(at(c, "X_LCamera")),
                     pose_from_json(at(c, "X_LForceTorque")));
  for (const nlohmann::json& X : at(j, "tool_offsets_X_KT")) {
    info.tool_offsets_X_KT.push_back(pose_from_json(X));
  }
  return info;
}

}  // namespace maintbot::ros2
