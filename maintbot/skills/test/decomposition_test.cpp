// The decomposition tables hold what the paper's section V-C says: each decision rule (9)–(14)
// once with its number and its truth table, and the slots of the sequences (4)–(6) in the
// paper's order.
#include "maintbot/skills/decomposition.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <set>
#include <string>
#include <vector>

namespace maintbot::skills {
namespace {

TEST(Rule9GetTool, TrueWhenFlangeEmptyOrCarriesAnotherTool) {
  EXPECT_TRUE(kGetToolRule(1u, std::nullopt));   // tool_{i-1} = ∅
  EXPECT_TRUE(kGetToolRule(1u, 0u));             // tool_i ≠ tool_{i-1}
  EXPECT_FALSE(kGetToolRule(1u, 1u));            // already mounted
  EXPECT_FALSE(kGetToolRule(std::nullopt, 0u));  // the step needs no tool
}

TEST(Rule10PutTool, TrueWhenNextToolDiffersOrPlanEnds) {
  EXPECT_TRUE(kPutToolRule(0u, 1u, false));
  EXPECT_TRUE(kPutToolRule(0u, std::nullopt, true));  // MP_{i+1} = ∅
  EXPECT_FALSE(kPutToolRule(0u, 0u, false));
  EXPECT_FALSE(kPutToolRule(std::nullopt, 0u, false));  // nothing mounted
}

TEST(Rule11RoughPos, TrueUnlessTheRobotIsAtTheGoal) {
  const Pose X_WG = pose_from_xyz_rpy(Vector3(0.4, 0.1, 0.2), Vector3(std::numbers::pi, 0, 0));
  EXPECT_FALSE(kRoughPosRule(X_WG, X_WG, 5e-4, 0.01));
  Pose near = X_WG;
  near.translation().x() += 4e-4;  // inside 0.5 mm
  EXPECT_FALSE(kRoughPosRule(X_WG, near, 5e-4, 0.01));
  Pose off = X_WG;
  off.translation().x() += 6e-4;
  EXPECT_TRUE(kRoughPosRule(X_WG, off, 5e-4, 0.01));
  Pose turned = X_WG;
  turned.linear() = turned.linear() * Eigen::AngleAxisd(0.02, Vector3::UnitZ()).toRotationMatrix();
  EXPECT_TRUE(kRoughPosRule(X_WG, turned, 5e-4, 0.01));
}

TEST(Rule12FinePos, TrueForUncertainGoalsWithFeatures) {
  EXPECT_TRUE(kFinePosRule(PoseSource::kPrior, true));
  EXPECT_TRUE(kFinePosRule(PoseSource::kPerceived, true));
  EXPECT_FALSE(kFinePosRule(PoseSource::kVerified, true));    // p_g = p_vp already
  EXPECT_FALSE(kFinePosRule(PoseSource::kPredefined, true));  // storage, rack
  EXPECT_FALSE(kFinePosRule(PoseSource::kPerceived, false));  // nothing to servo on
}

TEST(Rule13PutObj, TrueWhenNextStepIsOnAnotherComponent) {
  EXPECT_TRUE(kPutObjRule(2u, 1u, true));
  EXPECT_TRUE(kPutObjRule(std::nullopt, 1u, true));  // last step
  EXPECT_FALSE(kPutObjRule(1u, 1u, true));           // the next MP continues with it
  EXPECT_FALSE(kPutObjRule(2u, 1u, false));          // not holding it (assembled in place)
}

TEST(Rule14GetObj, TrueInAssemblyWhenNotHeld) {
  EXPECT_TRUE(kGetObjRule(planning::PlanSense::kAssembly, false));
  EXPECT_FALSE(kGetObjRule(planning::PlanSense::kAssembly, true));
  EXPECT_FALSE(kGetObjRule(planning::PlanSense::kDisassembly, false));
}

TEST(Rule10PutTool, NamesTheDisjunctThatDecided) {
  EXPECT_EQ(kPutToolRule.label_for(false), "(10) tool_{i+1} != tool_i");
  EXPECT_EQ(kPutToolRule.label_for(true), "(10) MP_{i+1} = {}");
  EXPECT_EQ(rule_of_label("(10) MP_{i+1} = {}"), &kPutToolRule);
}

TEST(DecompositionRules, HoldsEachOfTheSixRulesOnceInThePapersOrder) {
  ASSERT_EQ(kRules.size(), 6u);
  for (std::size_t i = 0; i < kRules.size(); ++i) {
    const Rule& rule = *kRules[i];
    EXPECT_EQ(rule.equation, 9 + static_cast<int>(i));  // (9) … (14), each once
    // The label starts with the equation number, as the logs and reports have always shown it.
    ASSERT_EQ(rule.label.front(), '(');
    EXPECT_EQ(std::stoi(std::string(rule.label.substr(1))), rule.equation);
    EXPECT_FALSE(rule.formula.empty());
    EXPECT_EQ(rule_of_label(rule.label), &rule);
  }
  // The skill primitive each rule inserts, as the paper names it.
  const std::vector<std::string_view> aps{"getTool", "putTool",  "roughPos",
                                          "finePos", "putObj_j", "getObj"};
  for (std::size_t i = 0; i < aps.size(); ++i) EXPECT_EQ(kRules[i]->ap, aps[i]);
  EXPECT_EQ(rule_of_label("(4) processObj twist"), nullptr);
}

std::vector<std::string> notations(const Sequence& sequence) {
  std::vector<std::string> out;
  for (const Slot& slot : sequence.slots) out.push_back(notation(slot));
  return out;
}

TEST(DecompositionSequences, Sequence4HasThePapersSlotsInOrder) {
  // MP^C(∀τ, ∀C) → [getTool_i] [getObj] move {processObj_1} … {processObj_n} move put [putTool_i]
  EXPECT_EQ(kSequence4.equation, 4);
  EXPECT_EQ(notations(kSequence4),
            (std::vector<std::string>{"[getTool_i]", "[getObj]", "move", "{processObj}", "move",
                                      "put", "[putTool_i]"}));
  const auto& s = kSequence4.slots;
  EXPECT_EQ(s[0].rule, &kGetToolRule);
  EXPECT_EQ(s[1].rule, &kGetObjRule);
  EXPECT_EQ(s[2].expands, 5);     // the approach is (5)
  EXPECT_EQ(s[3].rule, nullptr);  // the process is the MP's own
  EXPECT_EQ(s[4].expands, 5);
  EXPECT_EQ(s[5].expands, 6);  // put is (6)
  EXPECT_EQ(s[5].rule, &kPutObjRule);
  EXPECT_EQ(s[6].rule, &kPutToolRule);
  // Re-entry phases follow the slots: a retry from a phase runs every slot from there on.
  for (std::size_t i = 1; i < s.size(); ++i) {
    ASSERT_TRUE(s[i].phase && s[i - 1].phase);
    EXPECT_LE(*s[i - 1].phase, *s[i].phase) << notation(s[i]);
  }
  EXPECT_TRUE(s[0].kinds.contains(ApKind::kGetTool));
  EXPECT_FALSE(s[0].kinds.contains(ApKind::kFinePos));
  EXPECT_EQ(s[5].kinds.describe(), "putObj release");
}

TEST(DecompositionSequences, Sequences5And6HaveThePapersSlotsInOrder) {
  // move(∀τ, ∀C) → [roughPos] [finePos]
  EXPECT_EQ(kSequence5.equation, 5);
  EXPECT_EQ(notations(kSequence5), (std::vector<std::string>{"[roughPos]", "[finePos]"}));
  EXPECT_EQ(kSequence5.slots[0].rule, &kRoughPosRule);
  EXPECT_EQ(kSequence5.slots[1].rule, &kFinePosRule);
  // put(∀τ, ∀C) → [putObj_j] [move]
  EXPECT_EQ(kSequence6.equation, 6);
  EXPECT_EQ(notations(kSequence6), (std::vector<std::string>{"[putObj_j]", "[move]"}));
  EXPECT_EQ(kSequence6.slots[0].rule, &kPutObjRule);
  EXPECT_EQ(kSequence6.slots[1].rule, &kRoughPosRule);  // the release movement (11), Fig. 5
}

TEST(DecompositionSequences, EveryRuleGuardsASlotAndEverySlotIdIsUnique) {
  std::set<const Rule*> guarding;
  std::set<SlotId> ids;
  for (const Sequence* sequence : kSequences) {
    for (const Slot& slot : sequence->slots) {
      if (slot.rule) guarding.insert(slot.rule);
      EXPECT_TRUE(ids.insert(slot.id).second) << notation(slot);
      EXPECT_EQ(&slot_of(slot.id), &slot);
    }
  }
  EXPECT_EQ(guarding.size(), kRules.size());
}

TEST(DecompositionSequences, ProcessLabelNamesSequence4AndTheMp) {
  EXPECT_EQ(process_label(planning::Mp::kTwist), "(4) processObj twist");
  EXPECT_EQ(process_label(planning::Mp::kPull), "(4) processObj pull");
}

}  // namespace
}  // namespace maintbot::skills
