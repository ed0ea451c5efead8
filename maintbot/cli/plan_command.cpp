// `maintbot plan`: the disassembly and assembly plans, sdof and timing, as text or JSON.
#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <ostream>

#include "maintbot/cli/commands.hpp"
#include "maintbot/cli/internal.hpp"
#include "maintbot/planning/task_planner.hpp"

namespace maintbot::cli::internal {
namespace {

nlohmann::json steps_json(const model::Assembly& a, const planning::Plan& plan) {
  nlohmann::json steps = nlohmann::json::array();
  for (const planning::PlanStep& s : plan.steps) {
    steps.push_back({{"mp", planning::to_string(s.mp)},
                     {"component", a.component(s.component).name},
                     {"tool", model::to_string(s.tool)},
                     {"direction", vec_json(s.direction_W)},
                     {"travel", s.travel},
                     {"clear_travel", s.clear_travel},
                     {"pitch", s.pitch},
                     {"sdof", planning::to_string(s.sdof)}});
  }
  return steps;
}

nlohmann::json plan_json(const model::Assembly& a, const planning::TaskPlan& plan) {
  nlohmann::json sdof = nlohmann::json::object();
  nlohmann::json components = nlohmann::json::array();
  for (std::size_t i = 0; i < a.components().size(); ++i) {
    const planning::ComponentState& s = plan.initial[i];
    if (!s.present) continue;
    sdof[a.component(i).name] = planning::to_string(s.space.sdof);
    nlohmann::json c{{"name", a.component(i).name},
                     {"sdof", planning::to_string(s.space.sdof)},
                     {"directions", s.space.directions.size()}};
    if (s.space.sdof != planning::Sdof::kFix) c["chosen_direction"] = vec_json(s.space.chosen_W);
    if (s.space.rotation) {
      c["rotation_axis"] = vec_json(s.space.rotation->axis_W);
      c["helical"] = s.space.rotation->helical;
    }
    components.push_back(c);
  }
  return {{"name", a.name()},
          {"samples", plan.samples.size()},
          {"disassembly", steps_json(a, plan.disassembly)},
          {"assembly", steps_json(a, plan.assembly)},
          {"sdof", sdof},
          {"components", components},
          {"mp_count", plan.disassembly.steps.size() + plan.assembly.steps.size()},
          {"tool_fetches", plan.tool_fetches},
          {"planning_time_ms", plan.planning_time_ms}};
}

std::string plan_text(const model::Assembly& a, const planning::TaskPlan& plan) {
  std::string text = fmt::format(
      "plan '{}': {} components, {} sphere samples, {} tool fetches, {:.3f} ms\n", a.name(),
      a.components().size(), plan.samples.size(), plan.tool_fetches, plan.planning_time_ms);
  text += "sdof at the start:\n";
  for (std::size_t i = 0; i < a.components().size(); ++i) {
    const planning::ComponentState& s = plan.initial[i];
    if (!s.present) {
      text += fmt::format("  {:<16} absent\n", a.component(i).name);
      continue;
    }
    text += fmt::format("  {:<16} {:<5} {} direction{}{}\n", a.component(i).name,
                        planning::to_string(s.space.sdof), s.space.directions.size(),
                        s.space.directions.size() == 1 ? "" : "s",
                        a.component(i).is_base() ? " (base)" : "");
  }
  for (const planning::Plan* p : {&plan.disassembly, &plan.assembly}) {
    text += fmt::format("{} ({} MP):\n", planning::to_string(p->sense), p->steps.size());
    for (std::size_t k = 0; k < p->steps.size(); ++k) {
      const planning::PlanStep& s = p->steps[k];
      text += fmt::format("  {:>3}. {:<5} {:<16} {:<11} dir ({:+.3f}, {:+.3f}, {:+.3f})", k + 1,
                          planning::to_string(s.mp), a.component(s.component).name,
                          model::to_string(s.tool), s.direction_W.x(), s.direction_W.y(),
                          s.direction_W.z());
      if (s.travel > 0.0) text += fmt::format("  travel {:.4f} m", s.travel);
      // Pitches are fractions of a millimetre: in metres to four places 0.45 mm read 0.0004.
      if (s.pitch > 0.0) text += fmt::format("  pitch {:.2f} mm", s.pitch * 1e3);
      text += "\n";
    }
  }
  return text;
}

}  // namespace

int plan_command(const std::string& file, bool json, bool lenient, std::ostream& out,
                 std::ostream& err) {
  const model::Assembly assembly = load_scenario(file, lenient, err);
  const planning::TaskPlan task_plan = planning::TaskPlanner().plan(assembly);
  if (!task_plan.complete()) {
    err << "maintbot: " << planning::describe_blockage(assembly, task_plan) << "\n";
    return kBadInput;
  }
  if (json) {
    nlohmann::json j = plan_json(assembly, task_plan);
    j["warnings"] = geometry_warnings_json(assembly, lenient);
    out << j.dump(2) << "\n";
  } else {
    out << plan_text(assembly, task_plan);
  }
  return kSuccess;
}

}  // namespace maintbot::cli::internal
