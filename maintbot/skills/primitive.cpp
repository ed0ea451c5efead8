#include "maintbot/skills/primitive.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace maintbot::skills {

std::string_view to_string(ControlMode mode) {
  switch (mode) {
    case ControlMode::kNone: return "-";
    case ControlMode::kPos: return "pos";
    case ControlMode::kFtc: return "ftc";
    case ControlMode::kVsc: return "vsc";
  }
  return "?";
}

std::string_view to_string(ToolCmd cmd) {
  switch (cmd) {
    case ToolCmd::kNone: return "/";
    case ToolCmd::kAttach: return "attach";
    case ToolCmd::kDetach: return "detach";
    case ToolCmd::kOpen: return "open";
    case ToolCmd::kClose: return "close";
    case ToolCmd::kUnscrew: return "unscrew";
    case ToolCmd::kScrew: return "screw";
    case ToolCmd::kTurnOut: return "turn_out";
    case ToolCmd::kTurnIn: return "turn_in";
    case ToolCmd::kCalibrate: return "calibrate";
  }
  return "?";
}

std::string_view to_string(ApKind kind) {
  switch (kind) {
    case ApKind::kGetTool: return "getTool";
    case ApKind::kPutTool: return "putTool";
    case ApKind::kGetObj: return "getObj";
    case ApKind::kRoughPos: return "roughPos";
    case ApKind::kFinePos: return "finePos";
    case ApKind::kPutObj: return "putObj";
    case ApKind::kRelease: return "release";
    case ApKind::kProcess: return "process";
  }
  return "?";
}

namespace {
constexpr const char* kAxisNames[] = {"x", "y", "z", "a", "b", "c"};
}

std::string describe(const Predicate& p) {
  switch (p.kind) {
    case PredicateKind::kPoseReached:
      return fmt::format("pose_reached({:.4f} m, {:.4f} rad)", p.tolerance, p.angle_tolerance);
    case PredicateKind::kFeatureError: return fmt::format("feature_error<{:.2f} px", p.tolerance);
    case PredicateKind::kForceAbove:
      return fmt::format("|F_{}|>{:.1f}", kAxisNames[p.axis], p.threshold);
    case PredicateKind::kForceBelow:
      return fmt::format("|F_{}|<{:.1f}", kAxisNames[p.axis], p.threshold);
    case PredicateKind::kForceDrop:
      return fmt::format("force_drop(F_{}, {:.1f})", kAxisNames[p.axis], p.threshold);
    case PredicateKind::kTravelled: return fmt::format("travelled>{:.4f} m", p.tolerance);
    case PredicateKind::kToolDone: return "tool_done";
    case PredicateKind::kToolFault: return "tool_fault";
  }
  return "?";
}

std::string describe(const StopCondition& stop) {
  std::string out;
  const char* join = stop.all_of ? " & " : " | ";
  for (const Predicate& p : stop.success) out += (out.empty() ? "" : join) + describe(p);
  if (out.empty()) out = "none";
  if (!stop.failure.empty()) {
    std::string fail;
    for (const Predicate& p : stop.failure) fail += (fail.empty() ? "" : " | ") + describe(p);
    out += " ; fail: " + fail;
  }
  return out + fmt::format(" ; timeout {:.0f} s", stop.timeout);
}

std::string describe(const AxisModes& modes) {
  std::string out = "(";
  for (std::size_t i = 0; i < modes.size(); ++i) {
    out += fmt::format("{}{}", i == 0 ? "" : " ", to_string(modes[i]));
  }
  return out + ")";
}

bool uses_mode(const AxisModes& modes, ControlMode mode) {
  return std::find(modes.begin(), modes.end(), mode) != modes.end();
}

bool moves(const AxisModes& modes) {
  return std::any_of(modes.begin(), modes.end(),
                     [](ControlMode m) { return m != ControlMode::kNone; });
}

}  // namespace maintbot::skills
