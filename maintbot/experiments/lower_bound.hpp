// A kinematic lower bound on a task's execution time (issue 21): the program the interpreter
// decomposes in the nominal state, every skill primitive charged the least time the arm and the
// cell physically allow, summed. Nothing in the run can be faster, whatever its path, gains or
// profile; t_exe / t_lower_bound says how far a run is from what the arm could do.
//
// What each primitive is charged:
// - a motion between two poses: the rest-to-rest time of the joint displacement at the arm's
//   joint velocity limits and the controller's acceleration limit (motion::rest_to_rest_time),
//   the goal's joint configuration from the one IK (seeded where the arm is and at its home; the
//   tool's symmetry turn chosen for the least time where the executor may choose it). That is
//   the time-optimal motion on a straight joint line; where obstacles force a longer path, the
//   bound stays below what any path needs (tighter: the shortest collision-free path's own
//   time-optimal timing, not done);
// - a force-controlled stroke (insertion, engagement, a put's contact): its travel along the
//   force-controlled axes (a put's last place clearance only: above, it is free space) at the
//   admissible contact speed (the skills' contact speed cap), or the motion's time if longer;
// - a visual servo: one camera frame (it must see its features once), or the motion's time;
// - a thread turned by the screwdriver: its angle at the spindle's rated speed; a gripper's
//   turning stroke is its wrist motion (charged as a motion);
// - a grasp or a release: the fingers' settling time; a tool change: the changer's lock time;
// - the survey's frames at the camera's rate (add_survey).
// The times come back as skills::ModeTimes: path = motions, ftc = contact strokes and thread
// turns, vsc = servo frames, idle = tool commands (and the survey's frames).
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "maintbot/core/pose.hpp"
#include "maintbot/execution/profile.hpp"
#include "maintbot/execution/task.hpp"
#include "maintbot/experiments/metrics.hpp"
#include "maintbot/model/assembly.hpp"
#include "maintbot/robot/kinematics.hpp"
#include "maintbot/robot/robot_interface.hpp"
#include "maintbot/skills/dry_run.hpp"
#include "maintbot/skills/executor.hpp"

namespace maintbot::experiments {

struct LowerBoundLimits {
  robot::VectorX joint_velocity;      // rad/s, from the arm's file
  robot::VectorX joint_acceleration;  // rad/s^2, the fastest profile's controller limit
  double contact_speed = 0.03;        // m/s, admissible in contact
  double put_contact_travel = 0.01;   // m of a put's descent that must go at contact speed
  double camera_rate = 20.0;          // Hz
  double spindle_speed = 20.0;        // rad/s, the screwdriver's rated speed
  double grasp_time = 0.05;           // s, fingers settling on a part or open
  double tool_change_time = 0.0;      // s, the changer locking once in place
};

// The limits of `kinematics` in the cell: the arm's speeds, the fast profile's accelerations and
// contact speed, the simulated tools' limits, the assembly's camera rate.
[[nodiscard]] LowerBoundLimits cell_lower_bound_limits(const robot::Kinematics& kinematics,
                                                       const model::Assembly& assembly);

class LowerBoundExecutor final : public skills::Executor {
 public:
  // `X_KT`: per tool of `assembly`, its TCP in the coupling (flange) frame; `q_start` where the
  // arm stands when the task starts. `assembly` and `kinematics` outlive this.
  LowerBoundExecutor(const model::Assembly& assembly, const robot::Kinematics& kinematics,
                     std::vector<Pose> X_KT, robot::VectorX q_start, LowerBoundLimits limits);

  [[nodiscard]] skills::ApResult execute(const skills::SkillPrimitive& ap,
                                         const skills::WorldState& world) override;

  // Motions whose goal the IK did not reach (charged nothing: the bound stays a bound).
  [[nodiscard]] int ik_misses() const { return ik_misses_; }

 private:
  // The least time to any IK solution of the TCP `X_LT` (on the last link) at one of `goals`;
  // the configuration reached goes into q_ (and the goal's index into `chosen`).
  double move_time(const Pose& X_LT, const std::vector<Pose>& goals, std::size_t* chosen);
  [[nodiscard]] Pose tcp_on_last_link(std::optional<std::size_t> tool) const;

  const model::Assembly& assembly_;
  const robot::Kinematics& kinematics_;
  std::vector<Pose> X_KT_;
  robot::VectorX q_;
  robot::VectorX q_home_;
  LowerBoundLimits limits_;
  skills::NominalExecutor nominal_;  // the world's bookkeeping: held parts, threads done
  double phi_ = 0.0;                 // the tool's symmetry turn kept through contact
  int ik_misses_ = 0;
};

// The bound of `plan` on `robot` as it stands (call it before the run moves the arm): the program
// execution::TaskRun decomposes with `options`, run on a LowerBoundExecutor, and `survey_frames`
// at the camera's rate. t stays 0 when the nominal program does not complete.
[[nodiscard]] LowerBoundRecord task_lower_bound(const model::Assembly& assembly,
                                                const planning::TaskPlan& plan,
                                                robot::RobotInterface& robot,
                                                execution::RunOptions options, int survey_frames);

}  // namespace maintbot::experiments
