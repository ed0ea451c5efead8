// The one IK on a 7-axis arm (robots/panda, Franka's kinematics): it reaches poses given from
// configurations inside the limits, and its null-space motion keeps the joints further off their
// limits on average and draws the self-motion to the preferred posture, which the plain damped
// least squares does not.
#include <gtest/gtest.h>

#include <random>

#include "maintbot/robot/inverse_kinematics.hpp"
#include "maintbot/robot/urdf_reader.hpp"

namespace maintbot::robot {
namespace {

SerialChain panda() {
  const RobotDescription robot =
      read_urdf_file(std::string(MAINTBOT_SOURCE_DIR) + "/robots/panda/panda.urdf");
  return SerialChain(Pose::Identity(), robot.chain_joints(), robot.limits(),
                     robot.tip_in_last_moving_link(), Pose::Identity(), Pose::Identity());
}

// Smallest distance of any joint to its nearer limit, as a fraction of its range.
double limit_margin(const JointLimits& limits, const VectorX& q) {
  const VectorX range = limits.upper - limits.lower;
  return ((q - limits.lower).cwiseMin(limits.upper - q)).cwiseQuotient(range).minCoeff();
}

struct Outcome {
  int converged = 0;
  double mean_margin = 0.0;
  double worst_margin = 1.0;
};

// Goals from random configurations anywhere in the middle 90 % of each range (some 5 % from a
// limit), solved from starts 0.3 rad per joint away (inside the limits), as the executor's IK
// calls are: from the arm's current configuration to a goal near it.
Outcome solve_goals(const SerialChain& chain, const IkStep& step, std::uint64_t seed, int goals) {
  const JointLimits& limits = chain.limits();
  const VectorX mid = 0.5 * (limits.lower + limits.upper);
  const VectorX half = 0.45 * (limits.upper - limits.lower);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Outcome out;
  for (int k = 0; k < goals; ++k) {
    VectorX q_goal(chain.dof());
    VectorX q_start(chain.dof());
    for (Eigen::Index i = 0; i < q_goal.size(); ++i) {
      q_goal[i] = mid[i] + half[i] * unit(rng);
      q_start[i] = std::clamp(q_goal[i] + 0.3 * unit(rng), limits.lower[i], limits.upper[i]);
    }
    const Pose X_LF = chain.frame_on_last_link(ArmFrame::kFlange);
    const Pose X_WG = chain.forward(q_goal, X_LF);
    const IkResult r = solve_pose_ik(chain, X_LF, X_WG, q_start, {}, step);
    if (!r.converged) continue;
    ++out.converged;
    const double margin = limit_margin(limits, r.q);
    out.mean_margin += margin;
    out.worst_margin = std::min(out.worst_margin, margin);
  }
  out.mean_margin /= std::max(out.converged, 1);
  return out;
}

TEST(RedundantIk, PandaReachesPosesFurtherFromItsLimitsOnAverage) {
  const SerialChain chain = panda();
  ASSERT_EQ(chain.dof(), 7);
  IkStep with;
  with.max_iterations = 1000;
  with.max_step_rad = 0.2;
  IkStep without = with;
  without.posture_gain = 0.0;
  without.limit_gain = 0.0;
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    const Outcome a = solve_goals(chain, with, seed, 40);
    const Outcome b = solve_goals(chain, without, seed, 40);
    std::cout << "seed " << seed << ": null space " << a.converged << "/40 mean margin "
              << a.mean_margin << " worst " << a.worst_margin << "; plain " << b.converged
              << "/40 mean " << b.mean_margin << " worst " << b.worst_margin << "\n";
    EXPECT_GE(a.converged, 39) << seed;
    // On average further from the limits; not every solution (a goal may need a joint near its
    // limit that no self-motion frees: the worst margins printed above are 0.07 % to 2.5 %).
    EXPECT_GT(a.mean_margin, b.mean_margin) << seed;
  }
}

// A preferred posture that solves the goal draws the self-motion there: from Franka's "ready"
// pose with the elbow swung (joints 1 and 3 turned against each other, the flange a few
// centimetres off), the IK ends much nearer the posture than the plain least squares does.
TEST(RedundantIk, DrawsTheSelfMotionTowardsThePreferredPosture) {
  const SerialChain chain = panda();
  const VectorX ready = (VectorX(7) << 0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785).finished();
  const Pose X_LF = chain.frame_on_last_link(ArmFrame::kFlange);
  const Pose X_WG = chain.forward(ready, X_LF);
  VectorX start = ready;
  start[0] += 0.3;
  start[2] -= 0.3;
  const auto distance = [&](const IkStep& step) {
    const IkResult r = solve_ik(
        chain, X_LF, start, [&](const Pose& X_WF) { return pose_error(X_WF, X_WG); },
        [&](const Vector6& e) { return e.norm() < 1e-9; }, step);
    EXPECT_TRUE(r.converged);
    return (r.q - ready).cwiseAbs().maxCoeff();
  };
  IkStep with;
  with.max_iterations = 2000;
  with.max_step_rad = 0.1;
  with.preferred_q = std::span<const double>(ready.data(), 7);
  with.posture_gain = 0.5;
  IkStep without = with;
  without.posture_gain = 0.0;
  without.limit_gain = 0.0;
  const double d_with = distance(with);
  const double d_without = distance(without);
  std::cout << "from 0.3 rad off: " << d_with << " rad with the posture, " << d_without
            << " without\n";
  EXPECT_LT(d_with, 0.5 * d_without);
}

}  // namespace
}  // namespace maintbot::robot
