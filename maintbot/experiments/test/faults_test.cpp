// Fault injection and recovery (issue 9): the fault list and the scenario's `faults:` section
// refuse bad input with where and why; injected faults are seen by the stop condition or monitor
// meant to see them, classified, recovered from (or, for a screw that cannot come out, reported
// with what stays in place), and the safety monitor counts a violation that is injected on
// purpose. The end-to-end trials use the fast profile and the noise-model perception (one trial
// each, 4-12 s); the campaign figures are in the README.
#include "maintbot/experiments/faults.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <string>

#include "maintbot/experiments/trial.hpp"
#include "maintbot/model/loader.hpp"
#include "maintbot/sim/arm_kinematics.hpp"
#include "maintbot/sim/cell.hpp"
#include "maintbot/sim/fault_injection.hpp"
#include "maintbot/sim/simulated_robot.hpp"

namespace maintbot::experiments {
namespace {

model::Assembly scenario(const std::string& name) {
  return model::load_assembly(std::string(MAINTBOT_SOURCE_DIR) + "/scenarios/" + name +
                              "/assembly.yaml");
}

std::string input_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(FaultList, AllIsTheBaselineAndTheSevenClassesOfTheIssue) {
  const auto all = parse_fault_classes("all");
  ASSERT_EQ(all.size(), 8u);
  EXPECT_FALSE(all.front().has_value());
  EXPECT_EQ(all[1], FaultKind::kStuckScrew);
  EXPECT_EQ(all[7], FaultKind::kMissingPart);
  const auto two = parse_fault_classes("grasp_slip, ft_spikes,grasp_slip");
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two[0], FaultKind::kGraspSlip);
  EXPECT_EQ(two[1], FaultKind::kForceTorqueSpikes);
  EXPECT_EQ(parse_fault_classes("stale_sensor,none").size(), 2u);
}

TEST(FaultList, UnknownOrEmptyEntriesSayWhichAndWhatIsValid) {
  const std::string unknown = input_error([] { (void)parse_fault_classes("grasp_slip,gremlins"); });
  EXPECT_NE(unknown.find("unknown fault class 'gremlins'"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("stuck_screw"), std::string::npos) << unknown;
  const std::string empty = input_error([] { (void)parse_fault_classes("cam_out,,ft_spikes"); });
  EXPECT_NE(empty.find("entry 2"), std::string::npos) << empty;
}

TEST(ScenarioFaults, TheSectionListsClassesOrClassesOnAComponent) {
  const model::Assembly peg = scenario("peg_in_hole");
  const auto faults = parse_scenario_faults(
      "name: x\nfaults:\n  - ft_spikes\n  - {kind: grasp_slip, component: peg}\n", "s.yaml", peg);
  ASSERT_EQ(faults.size(), 2u);
  EXPECT_EQ(faults[0].kind, FaultKind::kForceTorqueSpikes);
  EXPECT_EQ(faults[1].kind, FaultKind::kGraspSlip);
  EXPECT_EQ(faults[1].component, "peg");
  EXPECT_EQ(faults[1].where.line, 4u);
  EXPECT_TRUE(parse_scenario_faults("name: x\n", "s.yaml", peg).empty());
  // The model loader lets the section through.
  std::ifstream in(std::string(MAINTBOT_SOURCE_DIR) + "/scenarios/peg_in_hole/assembly.yaml");
  std::stringstream text;
  text << in.rdbuf() << "\nfaults: [grasp_slip]\n";
  EXPECT_NO_THROW((void)model::load_assembly_from_string(text.str(), "peg+faults.yaml"));
}

TEST(ScenarioFaults, MalformedSectionsGiveFileLineAndColumn) {
  const model::Assembly peg = scenario("peg_in_hole");
  const auto error = [&](const std::string& yaml) {
    return input_error([&] { (void)parse_scenario_faults(yaml, "s.yaml", peg); });
  };
  EXPECT_EQ(error("faults: stuck_screw\n"),
            "s.yaml:1:9: faults: wrong type, expected a list of fault classes");
  EXPECT_EQ(error("faults:\n  - ft_spikes\n  - gremlins\n")
                .rfind("s.yaml:3:5: fault: unknown class 'gremlins' (expected one of", 0),
            0u);
  EXPECT_EQ(error("faults:\n  - {kind: cam_out, colour: red}\n"),
            "s.yaml:2:21: fault: unknown key 'colour' (allowed: kind, component)");
  EXPECT_EQ(error("faults:\n  - {component: peg}\n"), "s.yaml:2:5: fault: missing key 'kind'");
  EXPECT_EQ(error("faults:\n  - {kind: grasp_slip, component: bolt}\n"),
            "s.yaml:2:35: fault component: no component named 'bolt' in 'peg_in_hole'");
  EXPECT_EQ(error("faults: [grasp_slip\n").rfind("s.yaml:2:1: YAML syntax error", 0), 0u)
      << error("faults: [grasp_slip\n");
}

TrialOptions faulted(FaultKind kind, std::uint64_t seed) {
  TrialOptions o;
  o.profile = "fast";
  o.seed = seed;
  o.arm_mjcf = sim::default_arm_mjcf_path();
  o.perception = PerceptionMode::kNoiseModel;
  o.faults = {{kind, {}, {}}};
  return o;
}

const FaultRecord& only_fault(const TrialRecord& r) {
  EXPECT_EQ(r.faults.size(), 1u);
  return r.faults.front();
}

// The first grasp of the peg loses its squeeze while the peg is pulled out (a pressure drop; the
// grasp holds by friction alone, so the peg goes where its weight and the bore take it): the
// gripper's effort drop ends the move with kGraspLost the same control cycle, the run classifies
// it as a device failure, waits for the part to come to rest, re-localizes it and grasps it
// again, and the task completes. Seeds 1 and 2. (Seed 3's peg stays askew in its bore; the
// re-grasp holds it so and the insertion finds no contact: the campaign's grasp_slip row in the
// README counts those.)
TEST(FaultTrial, GraspSlipIsDetectedByGraspLostAndRegrasped) {
  for (const std::uint64_t seed : {1u, 2u}) {
    SCOPED_TRACE(seed);
    const TrialRecord r = run_trial(scenario("peg_in_hole"), faulted(FaultKind::kGraspSlip, seed));
    const FaultRecord& f = only_fault(r);
    EXPECT_TRUE(f.detected);
    EXPECT_EQ(f.detected_by, "grasp_lost");
    EXPECT_EQ(f.cause, "device");
    EXPECT_EQ(f.target, "peg");
    EXPECT_NE(f.recovery.find("re-grasp"), std::string::npos) << f.recovery;
    // Injected 0.3-1.5 s after the pads took the peg: seen the same control cycle in the pull,
    // or when the grasp ends if it struck while the fingers were still settling (seed 2: 0.13 s),
    // and reported after the 1 s wait for the dropped part to settle.
    EXPECT_GT(f.t_injected, 9.0);
    EXPECT_GE(f.t_detected - f.t_injected, 1.0 - 1e-6);
    EXPECT_LT(f.t_detected - f.t_injected, 1.2);
    EXPECT_EQ(f.outcome, "recovered") << f.explanation;
    EXPECT_TRUE(r.success) << r.reason;
    EXPECT_EQ(r.safety.violations(), 0) << r.safety.first_violation;
  }
}

// 30 % frame drops and a 2.5 s burst without markers from the first fine positioning: finePos
// stops with kFeaturesLost after its 1 s of fewer than three markers, the target is re-localized
// and the approach falls back to position control; the compliant grasp and insertion do the rest.
TEST(FaultTrial, FeatureLossOnFinePosFallsBackToPositionControlWithRelocalization) {
  const TrialRecord r = run_trial(scenario("peg_in_hole"), faulted(FaultKind::kFrameDrops, 1));
  const FaultRecord& f = only_fault(r);
  EXPECT_TRUE(f.detected);
  EXPECT_EQ(f.detected_by, "features_lost");
  EXPECT_EQ(f.cause, "sense_and_control");
  EXPECT_NE(f.recovery.find("re-localized, fall back to position control"), std::string::npos)
      << f.recovery;
  EXPECT_NEAR(f.t_detected - f.t_injected, 1.0, 0.1);
  EXPECT_EQ(f.outcome, "recovered") << f.explanation;
  EXPECT_TRUE(r.success) << r.reason;
  // The fall-back leaves the rest of the MP to position control: one finePos in the run only.
  EXPECT_LT(r.times.vsc, 2.0);
}

// Joint state and wrench freeze for 0.5 s: the controller's watchdog stops the arm, which the
// safety monitor confirms (no stale_not_stopped breach), and the run goes on.
TEST(FaultTrial, StaleSensorDataStopsTheArmAndTheRunGoesOn) {
  const TrialRecord r = run_trial(scenario("peg_in_hole"), faulted(FaultKind::kStaleSensor, 2));
  const FaultRecord& f = only_fault(r);
  EXPECT_TRUE(f.detected);
  EXPECT_EQ(r.safety.stale_episodes, 1);
  EXPECT_EQ(r.safety.stale_not_stopped, 0);
  EXPECT_LT(r.safety.longest_stop_s, 0.3);
  EXPECT_GT(r.safety.cycles, 10000);
  EXPECT_EQ(r.safety.violations(), 0) << r.safety.first_violation;
  EXPECT_EQ(f.outcome, "recovered") << f.explanation;
  EXPECT_TRUE(r.success) << r.reason;
}

// The valve's first screw needs 1.5 × the screwdriver's 3 N·m: the torque-limit stop condition
// sees it at 0.8 × 3 = 2.4 N·m, the retry goes up by 1.25 to the tool's 3.0 N·m maximum and
// stops there; the bit lets go each time, the plan goes around the screw (the hose and the other
// screw come out, the valve it holds stays) and the report names the screw and what it holds.
TEST(FaultTrial, StuckScrewIsRetriedUpToTheToolMaximumThenPlannedAround) {
  const TrialRecord r = run_trial(scenario("valve"), faulted(FaultKind::kStuckScrew, 1));
  const FaultRecord& f = only_fault(r);
  EXPECT_EQ(f.target, "screw_2");
  EXPECT_TRUE(f.detected);
  EXPECT_EQ(f.detected_by, "torque_limit");
  EXPECT_EQ(f.cause, "device");
  EXPECT_NE(f.recovery.find("retry with torque limit 3.00 N·m"), std::string::npos) << f.recovery;
  EXPECT_NE(f.recovery.find("gave up: already at the tool's torque limit 3.00 N·m"),
            std::string::npos)
      << f.recovery;
  EXPECT_NE(f.recovery.find("replanned around 'screw_2'"), std::string::npos) << f.recovery;
  EXPECT_EQ(f.outcome, "explained_failure") << f.explanation;
  EXPECT_NE(f.explanation.find("left in place with it: 'valve'"), std::string::npos)
      << f.explanation;
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.reason, "disassembly: could not remove 'screw_2'");
  EXPECT_EQ(r.not_removed, (std::vector<std::string>{"screw_2", "valve"}));
  // Two torque-limit stops on the screw, no third try beyond the tool's maximum.
  const auto stops = std::count_if(r.events.begin(), r.events.end(), [](const FailureEvent& e) {
    return e.component == "screw_2" && e.signal == "torque_limit";
  });
  EXPECT_EQ(stops, 2);
}

// The cap seized on the tank (1.5 × the wrist's 3 N·m): each turning stroke stops at the wrist's
// torque limit, 2.4 N·m, then 3.0 N·m on the retry, the gripper lets go each time, and the cap
// is named as what cannot come off; the strokes never press on into the wrench guard (they did,
// 57–59 contact-force breaches a trial, before the stroke had a torque limit).
TEST(FaultTrial, ASeizedCapStopsAtTheWristsTorqueLimitAndIsNamed) {
  const TrialRecord r =
      run_trial(scenario("cooling_lubricant"), faulted(FaultKind::kStuckScrew, 1));
  const FaultRecord& f = only_fault(r);
  EXPECT_EQ(f.target, "cap");
  EXPECT_EQ(f.detected_by, "torque_limit");
  EXPECT_NE(f.recovery.find("retry with torque limit 3.00 N·m"), std::string::npos) << f.recovery;
  EXPECT_NE(f.recovery.find("gripper opened"), std::string::npos) << f.recovery;
  EXPECT_EQ(f.outcome, "explained_failure") << f.explanation;
  EXPECT_EQ(r.not_removed, (std::vector<std::string>{"cap"}));
  const auto stops = std::count_if(r.events.begin(), r.events.end(), [](const FailureEvent& e) {
    return e.component == "cap" && e.signal == "torque_limit";
  });
  EXPECT_EQ(stops, 2);
  EXPECT_EQ(r.safety.violations(), 0) << r.safety.first_violation;
  EXPECT_LT(r.safety.peak_contact_force, 40.0);
}

// Every perceived pose 60 mm and 10° off (rendered survey). The servo on the plate closes from
// that far with the camera tilted (7 mm, 4° off); the interpreter takes the difference as the
// survey's, corrects every surveyed pose, looks at each again, servoes once more from near, and
// both screws, the plate and their way back go where the parts are: no stop fires.
TEST(FaultTrial, ALocalizationErrorOutsideTheServosBasinIsCorrectedAcrossTheSurvey) {
  TrialOptions o = faulted(FaultKind::kLocalizationError, 2);
  o.perception = PerceptionMode::kRendered;
  const TrialRecord r = run_trial(scenario("panel"), o);
  const FaultRecord& f = only_fault(r);
  EXPECT_EQ(f.outcome, "tolerated") << f.explanation;
  EXPECT_TRUE(r.events.empty()) << r.events.front().signal;
  EXPECT_TRUE(r.success) << r.reason;
  EXPECT_EQ(r.safety.violations(), 0) << r.safety.first_violation;
}

// The monitor wrapped around the cell counts what the controller should never let through: a
// joint velocity command above the 2 rad/s limit, a non-finite command and an arm that keeps
// being commanded while its sensor data is stale.
TEST(FaultInjectingRobot, SafetyMonitorCatchesInjectedViolations) {
  const model::Assembly peg = scenario("peg_in_hole");
  const sim::CellDescription cell = sim::build_cell(peg, sim::default_arm_mjcf_path());
  sim::SimulatedRobot robot(cell);
  sim::TimedFaults timed;
  timed.stale_start_s = 0.1;
  timed.stale_duration_s = 0.2;
  sim::FaultInjectingRobot monitored(robot, {}, timed, control::SafetyMonitorLimits{});
  robot::VectorX qd = robot::VectorX::Zero(6);
  qd[0] = 2.5;
  (void)monitored.command_joint_velocity(qd);
  for (int k = 0; k < 20; ++k) monitored.step();  // 20 ms commanding 2.5 rad/s
  const auto v = [&](control::SafetyInvariant i) {
    return monitored.safety().violations[static_cast<std::size_t>(i)];
  };
  EXPECT_EQ(v(control::SafetyInvariant::kJointVelocity), 20);
  qd[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(monitored.command_joint_velocity(qd), robot::CommandResult::kRejected);
  monitored.step();
  EXPECT_EQ(v(control::SafetyInvariant::kNonFiniteCommand), 1);
  // A well-formed, slow command kept through the stale interval from 0.1 s to 0.3 s.
  qd[0] = 0.3;
  (void)monitored.command_joint_velocity(qd);
  while (monitored.time_s() < 0.35) monitored.step();
  // Frozen at 0.1 s, stale once 50 ms old (0.15 s), breached from the 45 ms reaction time after
  // that (0.195 s) to the end of the freeze (0.3 s): 105 steps of 1 ms.
  EXPECT_EQ(monitored.safety().stale_episodes, 1);
  EXPECT_NEAR(static_cast<double>(v(control::SafetyInvariant::kStaleNotStopped)), 105.0, 3.0);
  // What the controller reads was frozen: the wrench stamp stayed at the freeze.
  ASSERT_EQ(monitored.events().size(), 1u);
  EXPECT_EQ(monitored.events()[0].fault, "stale_sensor");
  EXPECT_EQ(v(control::SafetyInvariant::kJointPosition), 0);
}

}  // namespace
}  // namespace maintbot::experiments
