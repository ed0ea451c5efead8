#include "maintbot/planning/task_planner.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <limits>
#include <stdexcept>
#include <utility>

#include "maintbot/core/error.hpp"
#include "maintbot/planning/block_sequencer.hpp"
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

// The partners `c` holds on by retention (a push-in plug's port) that a wave-mate of `c` also
// touches: while that mate holds the partner down, c can be pulled without lifting it.
std::vector<std::size_t> retention_partners(const model::Assembly& a, std::size_t c,
                                            const std::vector<std::size_t>& wave) {
  std::vector<std::size_t> partners;
  for (const std::size_t k : a.contacts_of(c)) {
    const model::Contact& contact = a.contact(k);
    if (contact.retention_force <= 0.0) continue;
    const std::size_t partner = contact.other(c);
    const bool mate_touches = std::any_of(wave.begin(), wave.end(), [&](std::size_t m) {
      return m != c && std::any_of(a.contacts_of(m).begin(), a.contacts_of(m).end(),
                                   [&](std::size_t j) { return a.contact(j).other(m) == partner; });
    });
    if (mate_touches) partners.push_back(partner);
  }
  return partners;
}

// The disassembly steps of an order, each from the component's space at its own time of removal:
// the space of its wave, or queried again when a wave-mate in contact went before it.
class StepBuilder {
 public:
  StepBuilder(const model::Assembly& a, std::span<const Pose> X_WC,
              const std::vector<bool>& present, const std::vector<std::size_t>& wave_of,
              const std::vector<DisassemblySpace>& at_wave, const SphereSamples& samples,
              const PlannerOptions& options)
      : a_(a),
        X_WC_(X_WC),
        present_(present),
        wave_of_(wave_of),
        at_wave_(at_wave),
        query_(samples, options.tolerances),
        explicit_put_(options.explicit_put),
        rank_(a.components().size(), kNone) {}

  Plan build(const std::vector<std::size_t>& order) {
    std::fill(rank_.begin(), rank_.end(), kNone);
    for (std::size_t r = 0; r < order.size(); ++r) rank_[order[r]] = r;
    Plan plan;
    plan.steps.reserve(order.size() * (explicit_put_ ? 2 : 1));
    for (const std::size_t i : order) {
      const PlanStep step = process_step(i);
      plan.steps.push_back(step);
      if (explicit_put_) {
        PlanStep put;
        put.mp = Mp::kPut;
        put.component = i;
        put.tool = step.tool;  // the tool that holds it
        const Pose& X_WS = a_.component(i).X_WS.value_or(X_WC_[i]);
        put.direction_W = -(X_WS.linear() * Vector3::UnitZ());  // set down onto the storage
        put.sdof = Sdof::kFree;
        plan.steps.push_back(put);
      }
    }
    return plan;
  }

 private:
  [[nodiscard]] bool alive_at(std::size_t j, std::size_t i) const {
    return present_[j] && (rank_[j] == kNone || rank_[j] > rank_[i]);
  }

  PlanStep process_step(std::size_t i) {
    bool dirty = false;
    for (const std::size_t k : a_.contacts_of(i)) {
      const std::size_t j = a_.contact(k).other(i);
      dirty |= wave_of_[j] == wave_of_[i] && rank_[j] < rank_[i];
    }
    DisassemblySpace requeried;
    if (dirty) {  // a wave-mate before it took constraints away: query again
      constraints_.clear();
      for (const std::size_t k : a_.contacts_of(i)) {
        if (alive_at(a_.contact(k).other(i), i))
          constraints_.push_back(constraint_of(a_, X_WC_, k, i));
      }
      requeried = query_.compute(constraints_);
    }
    const DisassemblySpace& space = dirty ? requeried : at_wave_[i];

    PlanStep step;
    step.mp = process_primitive(space.sdof);
    step.component = i;
    step.tool = infer_tool(a_.component(i).kind, step.mp);
    if (!a_.find_tool(step.tool)) {
      throw ScenarioError(fmt::format("component '{}' needs a {}, which the tool rack lacks",
                                      a_.component(i).name, model::to_string(step.tool)));
    }
    step.direction_W = space.chosen_W;
    step.sdof = space.sdof;
    double thread = 0.0, inserted = 0.0, axis_overlap = 0.0;
    for (const std::size_t k : a_.contacts_of(i)) {
      const model::Contact& c = a_.contact(k);
      const std::size_t j = c.other(i);
      if (!alive_at(j, i)) continue;
      if (c.type == model::ContactType::kScrewed) {
        thread = std::max(thread, c.thread_length);
        if (step.pitch == 0.0) step.pitch = c.pitch;
      }
      if (c.type == model::ContactType::kScrewed || c.type == model::ContactType::kConcentric) {
        const double o = overlap_along(a_, X_WC_, i, j, step.direction_W);
        axis_overlap = std::max(axis_overlap, o);
        if (c.type == model::ContactType::kConcentric) inserted = std::max(inserted, o);
      }
    }
    if (step.mp != Mp::kTwist) step.pitch = 0.0;
    step.travel = step.mp == Mp::kTwist ? thread : step.mp == Mp::kPull ? inserted : 0.0;
    step.clear_travel = std::max(step.travel, axis_overlap);
    return step;
  }

  const model::Assembly& a_;
  std::span<const Pose> X_WC_;
  const std::vector<bool>& present_;
  const std::vector<std::size_t>& wave_of_;
  const std::vector<DisassemblySpace>& at_wave_;
  DisassemblySpaceQuery query_;
  bool explicit_put_;
  std::vector<std::size_t> rank_;
  std::vector<ContactConstraint> constraints_;
};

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
  // ahead of their wave. `ahead_of[w]`: the wave's parts that go ahead, empty if none or all.
  std::vector<std::vector<std::size_t>> ahead_of(waves.size());
  for (std::size_t w = 0; w < waves.size(); ++w) {
    std::vector<std::size_t>& first = ahead_of[w];
    for (const std::size_t c : waves[w]) {
      if (!retention_partners(a, c, waves[w]).empty()) first.push_back(c);
    }
    if (first.size() == waves[w].size()) first.clear();
  }
  const auto without = [](const std::vector<std::size_t>& whole,
                          const std::vector<std::size_t>& first) {
    std::vector<std::size_t> rest;
    for (const std::size_t c : whole) {
      if (std::find(first.begin(), first.end(), c) == first.end()) rest.push_back(c);
    }
    return rest;
  };
  // Precedence as blocks, worked in order, any order inside one. Disassembly: the waves, each
  // after its parts that go ahead. Assembly: the waves reversed; a part that went ahead is pushed
  // back in with its retention force on the partner, which stays put when what already holds the
  // partner blocks that push (the valve on the manifold under the hose), so it may go in among
  // its wave-mates; otherwise it goes in after them.
  std::vector<std::vector<std::size_t>> disassembly_blocks, assembly_blocks;
  for (std::size_t w = 0; w < waves.size(); ++w) {
    if (!ahead_of[w].empty()) disassembly_blocks.push_back(ahead_of[w]);
    disassembly_blocks.push_back(without(waves[w], ahead_of[w]));
  }
  const auto stays_under_push = [&](std::size_t c) {
    const Vector3 push_W = -at_wave[c].chosen_W;
    for (const std::size_t p : retention_partners(a, c, waves[wave_of[c]])) {
      if (wave_of[p] == wave_of[c]) return false;
      const bool held =
          std::any_of(a.contacts_of(p).begin(), a.contacts_of(p).end(), [&](std::size_t k) {
            const std::size_t j = a.contact(k).other(p);
            const bool there =
                present[j] && j != c && (wave_of[j] == kNone || wave_of[j] > wave_of[c]);
            return there && !admits(constraint_of(a, X_WC, k, p), push_W, options_.tolerances);
          });
      if (!held) return false;
    }
    return true;
  };
  for (std::size_t w = waves.size(); w-- > 0;) {
    const std::vector<std::size_t>& first = ahead_of[w];
    if (first.empty() || std::all_of(first.begin(), first.end(), stays_under_push)) {
      assembly_blocks.push_back(waves[w]);
    } else {
      assembly_blocks.push_back(without(waves[w], first));
      assembly_blocks.push_back(first);
    }
  }

  // Sequencing: the fewest tool fetches over disassembly and assembly together (the assembly
  // entered with the tool the disassembly ended with), then travel; per wave when not joint.
  const auto tool_of = [&](std::size_t i, Sdof sdof) {
    return infer_tool(a.component(i).kind, process_primitive(sdof));
  };
  const auto nodes_of = [&](const std::vector<std::size_t>& block) {
    std::vector<SequenceNode> nodes;
    nodes.reserve(block.size());
    for (const std::size_t i : block)
      nodes.push_back({X_WC[i].translation(), tool_of(i, at_wave[i].sdof)});
    return nodes;
  };
  const Sequencer sequencer(options_.sequencing);
  // Assembly blocks that are the disassembly's reversed: the exact inverse is optimal, and only
  // the disassembly needs sequencing (block_sequencer.hpp); always so per wave.
  const bool mirrored = !options_.joint_sequencing ||
                        std::equal(assembly_blocks.begin(), assembly_blocks.end(),
                                   disassembly_blocks.rbegin(), disassembly_blocks.rend());
  if (mirrored) assembly_blocks.assign(disassembly_blocks.rbegin(), disassembly_blocks.rend());
  BlockChain chain{{}, request.start_W, request.current_tool, mirrored};
  for (const auto& block : disassembly_blocks) chain.blocks.push_back(nodes_of(block));
  if (!mirrored) {
    for (const auto& block : assembly_blocks) chain.blocks.push_back(nodes_of(block));
  }
  const BlockOrders orders = options_.joint_sequencing ? sequence_jointly(sequencer, chain)
                                                       : sequence_per_block(sequencer, chain);
  const auto worked = [&](std::size_t from, const std::vector<std::vector<std::size_t>>& blocks) {
    std::vector<std::size_t> order;
    for (std::size_t b = 0; b < blocks.size(); ++b) {
      for (const std::size_t k : orders.orders[from + b]) order.push_back(blocks[b][k]);
    }
    return order;
  };
  const std::vector<std::size_t> order = worked(0, disassembly_blocks);

  StepBuilder steps(a, X_WC, present, wave_of, at_wave, out.samples, options_);
  out.disassembly = steps.build(order);
  // The assembly puts back in its own order: its steps are those of the disassembly that order
  // reversed would be, inverted.
  std::vector<std::size_t> assembly_order =
      mirrored ? order : worked(disassembly_blocks.size(), assembly_blocks);
  if (!mirrored) std::reverse(assembly_order.begin(), assembly_order.end());
  out.assembly = inverse(assembly_order == order ? out.disassembly : steps.build(assembly_order));
  out.disassembly_blocks = std::move(disassembly_blocks);
  out.assembly_blocks = std::move(assembly_blocks);
  out.tool_fetches = tool_fetches({&out.disassembly, &out.assembly}, request.current_tool);
  out.planning_time_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_start).count();
  return out;
}

}  // namespace maintbot::planning
