// The Executor that runs skill primitives on any robot::RobotInterface through the switching
// controller: every control period it reads the joint state, the wrist wrench and the camera's
// point features, evaluates the hybrid move's laws per task-frame axis
// (control::SwitchingController), checks the stop condition λ (stop_condition.hpp), and sends
// the joint velocities. Tool commands go to the robot's tool interface. Time is charged per
// control cycle by mode (mode_clock.hpp). Its parts: set-points of an AP (setpoints.hpp), the
// control loop (control_loop.cpp), transfer routing (routing.cpp, transfer.cpp).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "maintbot/control/safety_filter.hpp"
#include "maintbot/control/switching_controller.hpp"
#include "maintbot/control/wrench_spike_filter.hpp"
#include "maintbot/execution/profile.hpp"
#include "maintbot/execution/setpoints.hpp"
#include "maintbot/execution/transfer_planner.hpp"
#include "maintbot/model/assembly.hpp"
#include "maintbot/perception/localization.hpp"
#include "maintbot/robot/robot_interface.hpp"
#include "maintbot/skills/executor.hpp"

namespace maintbot::execution {

// Per-cycle record for plots and safety monitors.
struct CycleSample {
  std::uint64_t move = 0;  // counts the moves (control loops) the executor has run
  double t = 0.0;
  Pose X_WT = Pose::Identity();
  Wrench F_K = Wrench::Zero();  // bias-free wrench in the task frame
  Twist V_K = Twist::Zero();    // switching-law output in the task frame
  double feature_error_px = 0.0;
  control::ControlStatus status = control::ControlStatus::kOk;
};

// The turns about its own axis a free-space move may take a tool at, as a count of equal steps:
// the screwdriver's bit works at any turn (12 tried, 30° apart), the gripper's two fingers every
// 180°.
[[nodiscard]] constexpr int tool_symmetry_order(model::ToolKind kind) {
  return kind == model::ToolKind::kScrewdriver ? 12 : 2;
}

// The camera pose in each tool's TCP frame (X_KT: the tool's TCP in its coupling frame, which
// is the flange frame when mounted), for SkillParameters::X_TCam_per_tool.
[[nodiscard]] std::vector<Pose> camera_in_tool_frames(const robot::RobotInterface& robot,
                                                      const std::vector<Pose>& X_KT);

// The gripper turning stroke for SkillParameters::turn_stroke: what the arm's last joint allows
// (its range less a margin at each end), at most what a friction grasp turns before it has to
// regrip (3 rad, routing.cpp): a wrist of ±90° turns 2.9 rad per stroke, the LWA4p's ±120°,
// the Panda's ±166° and the UR5's ±360° turn 3 rad.
[[nodiscard]] double wrist_stroke(const robot::Kinematics& kinematics);

class RobotExecutor final : public skills::Executor {
 public:
  // `tool_coupling_offsets` gives, per tool of the assembly, the TCP in the coupling frame
  // (X_KT): where the flange must be to take the tool from its rack. `robot` outlives this.
  RobotExecutor(const model::Assembly& assembly, robot::RobotInterface& robot,
                ExecutionProfile profile, std::vector<Pose> tool_coupling_offsets);

  [[nodiscard]] skills::ApResult execute(const skills::SkillPrimitive& ap,
                                         const skills::WorldState& world) override;

  // Called every control cycle (monitors, figure recording). Keep it cheap.
  using Observer = std::function<void(const CycleSample&)>;
  void set_observer(Observer observer) { observer_ = std::move(observer); }

  [[nodiscard]] const ExecutionProfile& profile() const { return profile_; }

  // F/T samples the spike filter kept out of the control laws, and when the first was (robot time,
  // -1 when none).
  [[nodiscard]] std::int64_t spikes_rejected() const { return wrench_filter_.spikes(); }
  [[nodiscard]] double first_spike_t() const { return wrench_filter_.first_spike_t(); }

  // Re-localization by perception (issue 17, relocalization.cpp): after a failure that leaves
  // the belief about a component wrong, a fine positioning that lost its features looks again at
  // the component whose markers it lost (its servo target), a lost grasp at the part that fell;
  // look_again() at the component asked for. The arm goes up and over to views of it (the
  // survey's, perception::views_around), takes an RGB-D frame at each and comes back the way it
  // went; perception finds the component in the frames (perception::relocalize, from the belief
  // and, for a dropped part, from where unexplained points lie). The pose found comes back in
  // ApResult::X_WC_observed (and so into the journal). Frames taken at one robot time serve every
  // look until the arm moves again. Off (the default): nothing is looked at again.
  struct RelocalizationOptions {
    bool enabled = false;
    std::size_t views = 2;        // frames per look, of the reachable views_around
    double depth_noise_m = 0.0;   // σ added to each frame's depth (the survey's sensor model)
    std::uint64_t seed = 1;       // of that noise
    double search_radius = 0.15;  // m around where a dropped part was held
    double table_z = 0.0;         // the table top in W (the cell's z = 0)
    perception::LocalizerOptions localizer;
  };
  void set_relocalization(RelocalizationOptions options) { relocalization_ = std::move(options); }

  // One look, for the trial's record.
  struct Relocalization {
    double t = 0.0;  // robot time the look started
    std::size_t component = 0;
    std::string reason;  // features_lost | grasp_lost | look_again
    int frames = 0;      // RGB-D frames taken (0: the previous look's were used)
    double motion_s = 0.0;    // robot time of the side trip to the views and back
    double compute_ms = 0.0;  // wall time: view choice, frames, localization (issue 17)
    std::string status;       // perception::ComponentStatus, or "no view" when none was reachable
    double inlier_fraction = 0.0;
    std::optional<Pose> X_WC;  // found (present or displaced)
  };
  [[nodiscard]] const std::vector<Relocalization>& relocalizations() const noexcept {
    return relocalizations_;
  }

  [[nodiscard]] std::optional<Pose> look_again(std::size_t component,
                                               const skills::WorldState& world) override;

  // Transfers on planned paths through `planner` (null: straight joint-space lines). Shared,
  // so that the caller can read the planner's query records.
  void set_transfer_planner(std::shared_ptr<TransferPlanner> planner) {
    transfer_planner_ = std::move(planner);
  }

  // What one skill primitive leaves to the next inside the executor (the robot holds the rest):
  // the tool-symmetry turn, the gripper strokes turned so far, whether the last AP ended in
  // contact and the F/T tare kept then. The execution journal stores it after every primitive
  // and a resumed run restores it; everything else is set up afresh by execute().
  struct CarriedState {
    double phi = 0.0;
    double turned = 0.0;
    bool in_contact = false;
    Wrench ft_bias = Wrench::Zero();  // mean of the tare's samples
    int ft_bias_samples = 0;
  };
  [[nodiscard]] CarriedState carried_state() const;
  // The tare comes back as one sample of its mean: the same bias() to the bit, and a non-zero
  // count, which is all execute() asks of it.
  void restore(const CarriedState& state);

 private:
  // The markers of servo_ a camera frame matched, by index.
  struct ServoMembers {
    std::array<std::size_t, control::kMaxFeaturePoints> index{};
    std::size_t count = 0;
    [[nodiscard]] bool same_as(const ServoMembers& o) const noexcept {
      return count == o.count && std::equal(index.begin(), index.begin() + count, o.index.begin());
    }
  };

  // The three kinds of AP: a tool change at the rack, a transfer between places, and the work at
  // a place (approach, fine positioning, grasp, process, place, retract).
  skills::ApResult::Signal run_tool_change(const skills::SkillPrimitive& ap, control::Setpoint& hm,
                                           const Pose& X_WT0, const Pose& X_FT, double deadline,
                                           skills::ModeTimes& times, std::string& detail);
  skills::ApResult::Signal run_at_place(const skills::SkillPrimitive& ap, control::Setpoint& hm,
                                        const Pose& X_WT0, const Pose& X_TC,
                                        const skills::WorldState& world, double deadline,
                                        skills::ApResult& result, std::string& detail);
  // A gripper turning stroke; `done`: it ended short of its turn because the part met its
  // seat or came free of its thread; `turned`: rad the part turned with the TCP.
  skills::ApResult::Signal run_wrist_stroke(const skills::SkillPrimitive& ap, control::Setpoint& hm,
                                            const Pose& X_WT0, double deadline,
                                            skills::ModeTimes& times, std::string& detail,
                                            bool& done, double& turned);
  // A wrist turn from X_WT0 by the AP's turn (hm.turn, else the shortest way to hm.X_WG) cut
  // to the last joint's range, through goals less than π apart; it ends on `until` (its pose
  // condition loosened on the goals before the last) or on `guard`. `stopped_short`: a
  // condition other than the pose ended it before the turn was done; `turned`: rad the TCP
  // turned about its z (signed).
  skills::ApResult::Signal run_wrist_turn(const skills::SkillPrimitive& ap, control::Setpoint& hm,
                                          const Pose& X_WT0,
                                          const std::vector<skills::Predicate>& until,
                                          const std::vector<skills::Predicate>& guard,
                                          double deadline, skills::ModeTimes& times,
                                          std::string& detail, bool& stopped_short,
                                          double& turned);
  // After a failure that leaves the belief about a component wrong (see RelocalizationOptions).
  void relocalize_after(const skills::SkillPrimitive& ap, skills::ApResult& result);
  // The component looked for in new views (or the last look's, if the arm has not moved since);
  // nullopt when it is not found or no view is reachable. The side trip's time goes to `times`.
  std::optional<Pose> look_for(std::size_t component, const Pose& X_WC_belief, bool search,
                               const char* reason, skills::ModeTimes& times);
  // Frames from up to RelocalizationOptions::views reachable views of `target`, and back. The
  // wall time of choosing the views and taking the frames (not of moving) goes to `compute_ms`.
  std::vector<robot::RgbdImage> take_views(const Vector3& target, skills::ModeTimes& times,
                                           double& compute_ms);
  // The components other than `except` where the world state puts them, the held one on the TCP.
  [[nodiscard]] std::vector<perception::PlacedShape> known_shapes(std::size_t except) const;

  // Runs one hybrid move to its end; returns the signal that ended it (kNone = success).
  skills::ApResult::Signal run_move(const skills::SkillPrimitive& ap, const control::Setpoint& hm,
                                    const std::vector<skills::Predicate>& success, bool all_of,
                                    const std::vector<skills::Predicate>& failure, double deadline,
                                    bool wait_for_tool, skills::ModeTimes& times,
                                    std::string& detail);
  // The F/T tare: unloaded samples standing still.
  void tare(skills::ModeTimes& times);
  // Matches the last camera frame's points to servo_: the current features into `in`, their
  // desired ones into `desired`; returns how many matched, with their mean pixel error.
  int match_servo_features(control::ControllerInput& in, control::FeatureSet& desired,
                           ServoMembers& members, double& feature_error) const;
  // A leg to an intermediate pose: `hm` until its goal is within the profile's via tolerance.
  skills::ApResult::Signal run_via_leg(const skills::SkillPrimitive& ap,
                                       const control::Setpoint& hm, double deadline,
                                       skills::ModeTimes& times, std::string& detail);
  // Follows a path of TCP poses: transfers (long horizontal legs) in joint space, the rest as
  // Cartesian position moves.
  skills::ApResult::Signal follow(const skills::SkillPrimitive& ap, control::Setpoint hm,
                                  const std::vector<Pose>& path,
                                  const std::vector<skills::Predicate>& failure, double deadline,
                                  skills::ModeTimes& times, std::string& detail);
  // Straight-line moves through via points above the table for transfers.
  std::vector<Pose> via_points(const Pose& X_WT, const Pose& X_WG) const;
  // X raised to height z, or lower where the arm would reach z only near a singularity.
  [[nodiscard]] Pose reachable_above(const Pose& X, double z) const;

  void read_state();
  // The wrist wrench through the spike filter (median of the last three samples; fed every
  // simulated step), and whether the joint state or the wrench is older than `safety` allows
  // (transfers stand still then, as the controller does).
  [[nodiscard]] Wrench filtered_wrench();
  [[nodiscard]] bool sensors_stale(const control::SafetyFilter& safety,
                                   double joint_state_time) const;
  [[nodiscard]] Pose tcp_pose() const;
  [[nodiscard]] double now() const { return robot_.time_s(); }
  void step_period(const control::JointVector& qd);
  [[nodiscard]] std::optional<std::size_t> mounted_tool_index() const;
  [[nodiscard]] std::optional<std::size_t> held_index() const;
  [[nodiscard]] bool gripper_mounted() const;
  void update_held(const skills::SkillPrimitive& ap, skills::ApResult::Signal signal);
  [[nodiscard]] bool issue_tool(const skills::SkillPrimitive& ap, std::string& detail);
  // Rotation about the TCP axis, among the mounted tool's symmetries (a parallel gripper turned
  // by π grips the same; a screwdriver bit by any angle), that puts the goal deepest inside the
  // joint limits (the last wrist joint turns only ±120°).
  [[nodiscard]] double choose_tool_symmetry(const Pose& X_WG) const;
  // The mounted tool's TCP on the arm's last link (the flange without a tool).
  [[nodiscard]] Pose tcp_on_last_link() const;
  // A wrist turn of `wanted` rad about the TCP's own z from X_WT0 cut to what the last joint's
  // range allows, with a margin: a gripper turning stroke or its way back.
  [[nodiscard]] double wrist_turn_within_range(const Pose& X_WT0, double wanted) const;
  // Joint configuration at X_WG (robot::solve_pose_ik) from the current one or the start-up one,
  // whichever lies deeper inside the limits; nullopt when out of reach within the limits.
  [[nodiscard]] std::optional<robot::VectorX> solve_ik(const Pose& X_WG) const;
  [[nodiscard]] std::optional<robot::VectorX> solve_ik_from(const Pose& X_WG,
                                                            robot::VectorX q) const;
  // Rough transfers run in joint space between inverse-kinematics solutions (the straight
  // Cartesian line would wind the last wrist joint into its limit), under the same safety checks.
  skills::ApResult::Signal run_joint_move(const robot::VectorX& q_goal, double deadline,
                                          skills::ModeTimes& times, std::string& detail);
  // A transfer to q_goal on a planned path when a planner is set, else (or when planning
  // fails) the straight joint-space move (transfer.cpp).
  skills::ApResult::Signal run_transfer(const robot::VectorX& q_goal, double deadline,
                                        skills::ModeTimes& times, std::string& detail);
  skills::ApResult::Signal run_timed_path(const motion::TimedPath& path, double deadline,
                                          skills::ModeTimes& times, std::string& detail);
  // The transfer's contact guard: true when the bias-free wrist force exceeds the safety limit.
  [[nodiscard]] bool transfer_force_exceeded(control::SafetyFilter& safety,
                                             const robot::VectorX& q);
  // What the arm carries (mounted tool, held part) and the known boxes of the objects the run
  // has put where the voxel map never saw them (parked tools, stored parts).
  [[nodiscard]] std::vector<motion::LinkShape> carried_shapes() const;
  [[nodiscard]] std::vector<KnownBox> known_boxes() const;

  const model::Assembly& assembly_;
  robot::RobotInterface& robot_;
  ExecutionProfile profile_;
  std::vector<Pose> X_KT_;               // per assembly tool
  std::vector<int> component_of_robot_;  // robot's component index → assembly index
  control::SwitchingController controller_;
  robot::JointState joints_;
  robot::CameraFrame frame_;
  robot::Matrix6X J_;
  robot::VectorX qd_command_;  // the joint velocity command handed to the robot
  Observer observer_;
  RelocalizationOptions relocalization_;
  std::vector<Relocalization> relocalizations_;
  perception::Scene look_scene_;  // the last look's frames ...
  double look_scene_t_ = -1.0;     // ... and the robot time they were taken at (-1: none)
  skills::ModeTimes look_times_;  // looks between APs (look_again), charged to the next AP
  // Its samples restart with every AP (nothing to journal); its spike count runs on.
  control::WrenchSpikeFilter wrench_filter_;
  bool in_contact_ = false;  // the previous AP ended in contact: keep its F/T bias
  double turned_ = 0.0;      // accumulated gripper turning strokes on the current component
  // The real TCP is the interpreter's TCP turned by phi_ about its z-axis (tool symmetry). The
  // interpreter only ever sees its own TCP.
  double phi_ = 0.0;
  robot::VectorX q_home_;  // the configuration at start-up, a second IK seed
  std::shared_ptr<TransferPlanner> transfer_planner_;
  const skills::WorldState* world_ = nullptr;  // of the AP being executed
  // What the arm holds (gripper or bit): the interpreter's belief at the AP's start, updated
  // from the tool's sensors (update_held, and a slip seen in the control loop).
  std::optional<std::size_t> held_;

  // Fine positioning: every marker that may guide the servo, with its desired image point, and
  // which of them the controller's move holds now.
  std::vector<ServoMarker> servo_;
  ServoMembers servo_members_;
  std::uint64_t moves_ = 0;
};

}  // namespace maintbot::execution
