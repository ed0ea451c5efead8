#include "maintbot/planning/task_planner.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <limits>
#include <stdexcept>
#include <utility>

#include "maintbot/core/error.hpp"
#include "maintbot/planning/sdof_graph.hpp"

namespace maintbot::planning {
namespace {

constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();

// How far i must travel along d until it is clear of partner j: j's leading extent minus i's
// trailing one (the insertion depth of a peg or plug, the bore plus thread of a screw).
double overlap_along(const model::Assembly& a, std::span<const Pose> X_WC, std::size_t i,
                     std::size_t j, const Vector3& d) {
  const double own_min = extent_along(a.component(i), X_WC[i], d).first;
  const double partner_max = extent_along(a.component(j), X_WC[j], d).second;
  return std::max(0.0, partner_max - own_min);
}

// The contacts that hold a component left in place: those with the non-base partners whose
// removal alone would free it; all of its live contacts when no single partner would.
std::vector<std::size_t> blocking_contacts(const SdofGraph& graph, std::size_t i) {
  const model::Assembly& a = graph.assembly();
  const std::vector<std::size_t> live = graph.live_contacts(i);
  DisassemblySpaceQuery query(graph.samples(), graph.tolerances());
  std::vector<std::size_t> blocking;
  std::vector<ContactConstraint> without;
  for (const std::size_t k : live) {
    const std::size_t partner = a.contact(k).other(i);
    if (a.component(partner).is_base()) continue;
    without.clear();
    for (const std::size_t m : live) {
      if (a.contact(m).other(i) != partner) without.push_back(constraint_of(a, graph.X_WC(), m, i));
    }
    if (query.compute(without).sdof != Sdof::kFix) blocking.push_back(k);
  }
  return blocking.empty() ? live : blocking;
}

}  // namespace

bool TaskPlan::complete() const {
  return std::all_of(left.begin(), left.end(),
                     [](const Blockage& b) { return b.marked_unremovable; });
}

std::vector<Blockage> TaskPlan::blocked() const {
  std::vector<Blockage> out;
  for (const Blockage& b : left) {
    if (!b.marked_unremovable) out.push_back(b);
  }
  return out;
}

Mp process_primitive(Sdof sdof) {
  switch (sdof) {
    case Sdof::kRot:
      return Mp::kTwist;
    case Sdof::kLin:
      return Mp::kPull;
    case Sdof::kFits:
    case Sdof::kAgpp:
    case Sdof::kFree:
      return Mp::kMove;
    case Sdof::kFix:
      break;
  }
  throw std::invalid_argument("a fixed component has no manipulation primitive");
}

model::ToolKind infer_tool(model::ComponentKind kind, Mp mp) {
  return kind == model::ComponentKind::kScrew && mp == Mp::kTwist ? model::ToolKind::kScrewdriver
                                                                  : model::ToolKind::kGripper;
}

std::string describe_blockage(const model::Assembly& assembly, const TaskPlan& plan) {
  const std::vector<Blockage> blocked = plan.blocked();
  if (blocked.empty()) return {};
  std::string text =
      fmt::format("interlocked assembly: {} component{} cannot be removed:", blocked.size(),
                  blocked.size() == 1 ? "" : "s");
  for (const Blockage& b : blocked) {
    text += fmt::format(" '{}' held by", assembly.component(b.component).name);
    for (std::size_t n = 0; n < b.contacts.size(); ++n) {
      const model::Contact& k = assembly.contact(b.contacts[n]);
      text += fmt::format("{} contact '{}' ({} with '{}')", n == 0 ? "" : ",", k.name,
                          model::to_string(k.type), assembly.component(k.other(b.component)).name);
    }
    text += ";";
  }
  text.back() = '.';
  return text;
}

TaskPlanner::TaskPlanner(PlannerOptions options) : options_(options) {
  if (options_.samples == 0) throw std::invalid_argument("PlannerOptions::samples must be > 0");
}

TaskPlan TaskPlanner::plan(const model::Assembly& a, const Observations& observations,
                           const PlanRequest& request) const {
  const auto t_start = std::chrono::steady_clock::now();
  const std::size_t n = a.components().size();
  const SourceLocation where{a.source_file(), 0, 0};
  const auto check = [&](std::size_t i, std::string_view what) {
    if (i >= n) {
      throw InputError(
          where, fmt::format("{}: component index {} out of range ({} components)", what, i, n));
    }
  };

  // The state the plan starts from: the prior fused with the observations and the request.
  std::vector<Pose> X_WC(n);
  for (std::size_t i = 0; i < n; ++i) X_WC[i] = a.X_WC(i);
  std::vector<bool> present(n, true);
  for (const std::size_t i : observations.absent) check(i, "absent"), present[i] = false;
  for (const Observations::Displaced& d : observations.displaced) {
    check(d.component, "displaced");
    if (!d.X_WC.matrix().allFinite()) {
      throw InputError(
          where,
          fmt::format("displaced '{}': observed pose is not finite", a.component(d.component).name),
          a.component(d.component).name);
    }
    X_WC[d.component] = d.X_WC;
  }
  for (const std::size_t i : request.already_removed)
    check(i, "already_removed"), present[i] = false;
  std::vector<char> unremovable(n, 0);
  for (const std::size_t i : request.unremovable) check(i, "unremovable"), unremovable[i] = 1;

  TaskPlan out;
  out.samples = SphereSamples(options_.samples, contact_directions(a, X_WC));
  SdofGraph graph(a, out.samples, X_WC, present, options_.tolerances);
  out.initial.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    out.initial[i].present = present[i];
    if (present[i]) out.initial[i].space = graph.space(i);
  }

  // Waves: everything removable now leaves together; δ updates what it touched.
  const auto removable = [&](std::size_t i) {
    return graph.present(i) && !a.component(i).is_base() && !unremovable[i] &&
           graph.sdof(i) != Sdof::kFix;
  };
  std::vector<std::vector<std::size_t>> waves;
  std::vector<DisassemblySpace> at_wave(n);
  std::vector<std::size_t> wave_of(n, kNone);
  std::vector<std::size_t> wave;
  for (std::size_t i = 0; i < n; ++i) {
    if (removable(i)) wave.push_back(i);
  }
  while (!wave.empty()) {
    for (const std::size_t i : wave) wave_of[i] = waves.size();
    std::vector<std::size_t> next;
    for (const std::size_t j : graph.remove(wave)) {
      if (removable(j)) next.push_back(j);
    }
    std::sort(next.begin(), next.end());
    for (const std::size_t i : wave) at_wave[i] = graph.take_space(i);
    waves.push_back(std::move(wave));
    wave = std::move(next);
  }
  out.waves = waves.size();
  out.rule_updates = graph.rule_updates();
  out.query_updates = graph.query_updates();
  for (std::size_t i = 0; i < n; ++i) {
    if (graph.present(i) && !a.component(i).is_base()) {
      out.left.push_back({i, unremovable[i] != 0, blocking_contacts(graph, i)});
    }
  }

  // Fixtures: a part held on by retention (a push-in hose) is pulled with the retention force on
  // its partner, so it leaves while the wave-mates that hold that partner down are still there
  // (pulled after the valve's screws, a 15 N hose lifts the 0.5 kg valve with it). Such parts go
  // ahead of their wave.
  {
    std::vector<std::vector<std::size_t>> split;
    for (std::vector<std::size_t>& w : waves) {
      std::vector<std::size_t> first, rest;
      for (const std::size_t c : w) {
        bool ahead = false;
        for (const std::size_t k : a.contacts_of(c)) {
          const model::Contact& contact = a.contact(k);
          if (contact.retention_force <= 0.0) continue;
          const std::size_t partner = contact.other(c);
          for (const std::size_t m : w) {
            if (m == c) continue;
            for (const std::size_t j : a.contacts_of(m)) ahead |= a.contact(j).other(m) == partner;
          }
        }
        (ahead ? first : rest).push_back(c);
      }
      if (!first.empty() && !rest.empty()) split.push_back(std::move(first));
      if (!first.empty() && rest.empty()) rest = std::move(first);
      split.push_back(std::move(rest));
    }
    waves = std::move(split);
  }

  // Sequencing: each wave as an open TSP path from where the last one ended, towards the next.
  const auto tool_of = [&](std::size_t i, Sdof sdof) {
    return infer_tool(a.component(i).kind, process_primitive(sdof));
  };
  const Sequencer sequencer(options_.sequencing);
  std::vector<std::size_t> order;
  order.reserve(n);
  std::optional<Vector3> at = request.start_W;
  std::optional<model::ToolKind> tool = request.current_tool;
  const auto nodes_of = [&](const std::vector<std::size_t>& w) {
    std::vector<SequenceNode> nodes;
    nodes.reserve(w.size());
    for (const std::size_t i : w)
      nodes.push_back({X_WC[i].translation(), tool_of(i, at_wave[i].sdof)});
    return nodes;
  };
  SequenceProblem problem;
  for (std::size_t w = 0; w < waves.size(); ++w) {
    problem.nodes = w == 0 ? nodes_of(waves[w]) : std::move(problem.next);
    problem.next = w + 1 < waves.size() ? nodes_of(waves[w + 1]) : std::vector<SequenceNode>{};
    problem.start_W = at;
    problem.start_tool = tool;
    const std::vector<std::size_t> wave_order = sequencer.order(problem);
    for (const std::size_t k : wave_order) order.push_back(waves[w][k]);
    at = problem.nodes[wave_order.back()].p_W;
    tool = problem.nodes[wave_order.back()].tool;
  }

  // Steps, each from the component's space at its own time of removal.
  std::vector<std::size_t> rank(n, kNone);
  for (std::size_t r = 0; r < order.size(); ++r) rank[order[r]] = r;
  const auto alive_at = [&](std::size_t j, std::size_t i) {
    return present[j] && (rank[j] == kNone || rank[j] > rank[i]);
  };
  DisassemblySpaceQuery query(out.samples, options_.tolerances);
  std::vector<ContactConstraint> constraints;
  const auto require_tool = [&](std::size_t i, model::ToolKind kind) {
    if (!a.find_tool(kind)) {
      throw ScenarioError(fmt::format("component '{}' needs a {}, which the tool rack lacks",
                                      a.component(i).name, model::to_string(kind)));
    }
  };
  out.disassembly.steps.reserve(order.size() * (options_.explicit_put ? 2 : 1));
  for (const std::size_t i : order) {
    bool dirty = false;
    for (const std::size_t k : a.contacts_of(i)) {
      const std::size_t j = a.contact(k).other(i);
      dirty |= wave_of[j] == wave_of[i] && rank[j] < rank[i];
    }
    DisassemblySpace space;
    if (dirty) {  // a wave-mate before it took constraints away: query again
      constraints.clear();
      for (const std::size_t k : a.contacts_of(i)) {
        if (alive_at(a.contact(k).other(i), i)) constraints.push_back(constraint_of(a, X_WC, k, i));
      }
      space = query.compute(constraints);
    } else {
      space = std::move(at_wave[i]);
    }

    PlanStep step;
    step.mp = process_primitive(space.sdof);
    step.component = i;
    step.tool = infer_tool(a.component(i).kind, step.mp);
    require_tool(i, step.tool);
    step.direction_W = space.chosen_W;
    step.sdof = space.sdof;
    double thread = 0.0, inserted = 0.0, axis_overlap = 0.0;
    for (const std::size_t k : a.contacts_of(i)) {
      const model::Contact& c = a.contact(k);
      const std::size_t j = c.other(i);
      if (!alive_at(j, i)) continue;
      if (c.type == model::ContactType::kScrewed) {
        thread = std::max(thread, c.thread_length);
        if (step.pitch == 0.0) step.pitch = c.pitch;
      }
      if (c.type == model::ContactType::kScrewed || c.type == model::ContactType::kConcentric) {
        const double o = overlap_along(a, X_WC, i, j, step.direction_W);
        axis_overlap = std::max(axis_overlap, o);
        if (c.type == model::ContactType::kConcentric) inserted = std::max(inserted, o);
      }
    }
    if (step.mp != Mp::kTwist) step.pitch = 0.0;
    step.travel = step.mp == Mp::kTwist ? thread : step.mp == Mp::kPull ? inserted : 0.0;
    step.clear_travel = std::max(step.travel, axis_overlap);
    out.disassembly.steps.push_back(step);

    if (options_.explicit_put) {
      PlanStep put;
      put.mp = Mp::kPut;
      put.component = i;
      put.tool = step.tool;  // the tool that holds it
      const Pose& X_WS = a.component(i).X_WS.value_or(X_WC[i]);
      put.direction_W = -(X_WS.linear() * Vector3::UnitZ());  // set down onto the storage
      put.sdof = Sdof::kFree;
      out.disassembly.steps.push_back(put);
    }
  }
  out.assembly = inverse(out.disassembly);
  out.planning_time_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_start).count();
  return out;
}

}  // namespace maintbot::planning
