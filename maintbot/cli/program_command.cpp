// `maintbot program`: the skill-primitive program the interpreter runs in the nominal state.
#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>

#include "maintbot/cli/commands.hpp"
#include "maintbot/cli/internal.hpp"
#include "maintbot/planning/task_planner.hpp"
#include "maintbot/skills/decomposition.hpp"
#include "maintbot/skills/dry_run.hpp"
#include "maintbot/skills/interpreter.hpp"

namespace maintbot::cli::internal {
namespace {

// What the decomposition tables say (section V-C): the sequences (4)–(6) slot by slot, and the
// rules (9)–(14) that guard the slots.
std::string describe_decomposition() {
  std::string text = "decomposition (section V-C): [x] at most once, {x} at least once\n";
  for (const skills::Sequence* sequence : skills::kSequences) {
    std::string slots;
    for (const skills::Slot& slot : sequence->slots)
      slots += fmt::format(" {}", skills::notation(slot));
    text += fmt::format("({}) {} →{}\n", sequence->equation, sequence->mp, slots);
    for (const skills::Slot& slot : sequence->slots) {
      const std::string rule = slot.rule ? fmt::format("rule ({})", slot.rule->equation) : "";
      const std::string expands = slot.expands ? fmt::format("is ({})", slot.expands) : "";
      const std::string_view phase = slot.phase ? skills::to_string(*slot.phase) : "of the move";
      text += fmt::format("    {:<14} {:<9} {:<7} phase {:<11} APs {}\n", skills::notation(slot),
                          rule, expands, phase, slot.kinds.describe());
    }
  }
  text += "rules (9)–(14): the AP inserted ← the paper's formula | our reading; the APs' label\n";
  for (const skills::Rule* rule : skills::kRules) {
    text += fmt::format("({:>2}) {:<9} ← {:<40} | {}\n", rule->equation, rule->ap, rule->formula,
                        rule->reading);
    text += fmt::format("     label \"{}\"", rule->label);
    if (rule == &skills::kPutToolRule) {
      text += fmt::format(", \"{}\" when there is no next step", skills::kPutToolRule.label_last);
    }
    text += "\n";
  }
  return text;
}

// The equation of the rule (9)–(14) whose label `label` is; null for a processObj or recovery AP.
nlohmann::json rule_equation(std::string_view label) {
  const skills::Rule* rule = skills::rule_of_label(label);
  return rule ? nlohmann::json(rule->equation) : nlohmann::json(nullptr);
}

// Runs the interpreter on the nominal dry-run executor (every move reaches its goal), so the
// listing is the program of the paper's Fig. 11 with the rule that decided each AP.
int print_program(const model::Assembly& assembly, const planning::TaskPlan& task_plan, bool json,
                  std::ostream& out, std::ostream& err) {
  skills::SkillParameters parameters;
  parameters.X_WT_home = pose_from_xyz_rpy(Vector3(0.45, 0.0, 0.35), Vector3(M_PI, 0.0, M_PI));
  const skills::Interpreter interpreter(assembly, parameters);
  skills::NominalExecutor executor(assembly);
  skills::WorldState world = skills::WorldState::nominal(assembly, parameters.X_WT_home);
  nlohmann::json listing = nlohmann::json::array();
  std::string text;
  double t = 0.0;
  // As in a trial (execution::TaskRun): the assembly's first tool stays on the flange.
  const std::optional<model::ToolKind> assembly_tool =
      task_plan.assembly.steps.empty() ? std::nullopt
                                       : std::optional(task_plan.assembly.steps.front().tool);
  for (const planning::Plan* plan : {&task_plan.disassembly, &task_plan.assembly}) {
    const skills::RunResult run =
        interpreter.run(*plan, executor, world, {}, t, {},
                        plan == &task_plan.disassembly ? assembly_tool : std::nullopt);
    if (!run.success) {
      err << "maintbot: the nominal program failed: " << run.reason << "\n";
      return kTaskFailed;
    }
    t = run.log.empty() ? t : run.log.back().t_end;
    for (const skills::ApRecord& rec : run.log) {
      const skills::SkillPrimitive& ap = rec.ap;
      const std::string tool = ap.tau.tool ? assembly.tools()[*ap.tau.tool].name : "/";
      const std::string component = ap.component ? assembly.component(*ap.component).name : "";
      const planning::PlanStep& step = plan->steps[ap.mp_index];
      const std::string mp =
          fmt::format("{}({}, {})", planning::to_string(step.mp),
                      assembly.component(step.component).name, model::to_string(step.tool));
      listing.push_back({{"ap", ap.name},
                         {"sense", planning::to_string(plan->sense)},
                         {"mp", mp},
                         {"component", component},
                         {"frame", skills::to_string(ap.hm.frame)},
                         {"control", skills::describe(ap.hm.control)},
                         {"tool", tool},
                         {"cmd", skills::to_string(ap.tau.cmd)},
                         {"stop", skills::describe(ap.lambda)},
                         {"rule", ap.rule},
                         {"rule_equation", rule_equation(ap.rule)},
                         {"t_start", rec.t_start},
                         {"t_end", rec.t_end}});
      text +=
          fmt::format("{:>4} {:<11} {:<10} {:<26} {:<6} {:<27} {:<12} {:<9} {}\n", listing.size(),
                      plan->sense == planning::PlanSense::kDisassembly ? "disassembly" : "assembly",
                      ap.name, mp, skills::to_string(ap.hm.frame), skills::describe(ap.hm.control),
                      tool, skills::to_string(ap.tau.cmd), ap.rule);
    }
  }
  if (json) {
    out << listing.dump(2) << "\n";
  } else {
    out << fmt::format("program '{}': {} skill primitives, {} tool fetches, {:.1f} s nominal\n",
                       assembly.name(), listing.size(), task_plan.tool_fetches, t)
        << text << "\n"
        << describe_decomposition();
  }
  return kSuccess;
}

}  // namespace

int program_command(const std::string& file, bool json, bool lenient, std::ostream& out,
                    std::ostream& err) {
  // The listing stays one JSON array: --lenient's warnings go to stderr only.
  const model::Assembly assembly = load_scenario(file, lenient, err);
  const planning::TaskPlan task_plan = planning::TaskPlanner().plan(assembly);
  if (!task_plan.complete()) {
    err << "maintbot: " << planning::describe_blockage(assembly, task_plan) << "\n";
    return kBadInput;
  }
  return print_program(assembly, task_plan, json, out, err);
}

}  // namespace maintbot::cli::internal
