// Path planning around a box placed in the valve cell between the tool rack and the work piece,
// the box known only through the voxel map built from rendered depth frames.
#include "maintbot/motion/path_planner.hpp"

#include <gtest/gtest.h>

#include "maintbot/perception/test/perception_test_support.hpp"
#include "maintbot/robot/test/facing_ik.hpp"

namespace maintbot::motion {
namespace {

namespace pt = perception::test;

// Damped least-squares IK of the tool centre to p, pointing down as at home with the arm's yaw
// towards p (the wrist roll of the home posture kept), from the home posture turned that way.
robot::VectorX tool_ik(const robot::Kinematics& kin, const Pose& X_LT, const Vector3& p) {
  const robot::test::FacingIk ik = robot::test::facing_ik(kin, X_LT, p);
  EXPECT_LT(pose_error(kin.forward(ik.q, X_LT), ik.X_WG).norm(), 1e-6)
      << "IK to " << p.transpose() << " ended at q = " << ik.q.transpose();
  return ik.q;
}

struct Cell {
  robot::SerialChain chain = sim::load_arm_kinematics(sim::default_arm_mjcf_path());
  Pose X_LT = Pose::Identity();
  robot::VectorX q_rack;   // gripper centre 0.25 m above the screwdriver's rack slot
  robot::VectorX q_valve;  // 0.15 m above the valve block
  Pose X_WB = Pose::Identity();
  Vector3 box_size{0.10, 0.10, 0.32};
  std::shared_ptr<perception::VoxelMap> map;
};

// The gripper's housing and fingers (sim/cell_tools.cpp: 0.06 m housing, fingers to 0.105 m).
constexpr double kGripperLength = 0.105;

Cell make_cell() {
  Cell c;
  c.X_LT = c.chain.frame_on_last_link(robot::ArmFrame::kFlange);
  c.X_LT.translation() += c.X_LT.linear() * Vector3(0, 0, kGripperLength);
  const model::Assembly valve = pt::scenario("valve");
  const Vector3 p_rack = valve.tools()[1].X_WR.translation() + Vector3(0, 0, 0.25);
  const Vector3 p_valve =
      valve.X_WC(*valve.find_component("valve")).translation() + Vector3(0, 0, 0.025 + 0.15);
  c.q_valve = tool_ik(c.chain, c.X_LT, p_valve);
  c.q_rack = tool_ik(c.chain, c.X_LT, p_rack);
  // The box stands on the table under the tool centre of the straight joint-space line's
  // midpoint: between the rack and the work piece, where that line must hit it.
  const Vector3 mid = c.chain.forward(0.5 * (c.q_rack + c.q_valve), c.X_LT).translation();
  c.X_WB.translation() = Vector3(mid.x(), mid.y(), 0.5 * c.box_size.z());
  // Render the cell with the box (a base component of the scene only; the planner never sees
  // the model) and build the voxel map from three views around it and one of the work piece.
  model::AssemblyData scene = valve.data();
  model::Component box;
  box.name = "obstacle";
  box.kind = model::ComponentKind::kBase;
  box.mass = 1.0;
  box.shape.type = model::ShapeType::kBox;
  box.shape.box_size = c.box_size;
  box.X_AC = scene.X_WA.inverse() * c.X_WB;
  scene.components.push_back(box);
  pt::SceneCamera camera{model::Assembly(scene)};
  c.map = std::make_shared<perception::VoxelMap>();
  const Vector3 top = c.X_WB.translation() + Vector3(0, 0, 0.5 * c.box_size.z());
  for (const Vector3& offset :
       {Vector3(-0.08, -0.08, 0.18), Vector3(0.08, -0.06, 0.18), Vector3(-0.06, 0.08, 0.18),
        Vector3(0.15, -0.20, 0.05), Vector3(-0.15, -0.20, 0.0)}) {
    if (!camera.move_camera(pt::look_at(top + offset, top - Vector3(0, 0, 0.1)))) continue;
    if (auto image = camera.capture(0.001, 7)) c.map->insert(perception::depth_to_cloud(*image));
  }
  EXPECT_GE(c.map->frames(), 1u);  // the box must have been seen for the test to mean anything
  if (camera.move_camera(pt::look_at(Vector3(0.38, 0.0, 0.42), Vector3(0.45, 0, 0.05)))) {
    if (auto image = camera.capture(0.001, 8)) c.map->insert(perception::depth_to_cloud(*image));
  }
  std::printf("voxel map from %zu frames\n", c.map->frames());
  return c;
}

std::vector<LinkShape> arm_with_gripper(const robot::SerialChain& chain, double padding) {
  std::vector<LinkShape> shapes = lwa4p_link_shapes(padding);
  shapes.push_back(held_box(chain, Vector3(0.08, 0.06, kGripperLength), 0.0, padding, 6));
  return shapes;
}

const Cell& cell() {
  static const Cell c = make_cell();
  return c;
}

// Every configuration of the timed path at 2 ms against the true box (no map, no padding), and
// the joint velocities against the limits.
void expect_executable(const PathResult& r, const Cell& c) {
  ASSERT_TRUE(r.success) << r.reason;
  CollisionChecker truth(c.chain, arm_with_gripper(c.chain, 0.0), nullptr);
  truth.add_box(c.X_WB, c.box_size);
  const TimedPath& path = r.path;
  EXPECT_LT((path.position(0.0) - c.q_rack).norm(), 1e-9);
  EXPECT_LT((path.position(path.duration()) - c.q_valve).norm(), 1e-9);
  int collisions = 0;
  double worst_rate = 0.0;
  for (double t = 0.0; t <= path.duration(); t += 0.002) {
    if (truth.in_collision(path.position(t))) ++collisions;
    worst_rate =
        std::max(worst_rate,
                 (path.velocity(t).array() / c.chain.limits().velocity.array()).abs().maxCoeff());
  }
  EXPECT_EQ(collisions, 0);
  EXPECT_LE(worst_rate, 1.0 + 1e-9);
  std::printf("%s: %.1f ms, %zu waypoints, %.2f s of motion, %zu checks, peak %.2f of vmax\n",
              std::string(to_string(r.method)).c_str(), r.planning_time_ms, path.waypoints().size(),
              path.duration(), r.collision_checks, worst_rate);
}

TEST(PathPlanner, StraightJointLineThroughTheBoxCollides) {
  const Cell& c = cell();
  CollisionChecker truth(c.chain, arm_with_gripper(c.chain, 0.0), nullptr);
  truth.add_box(c.X_WB, c.box_size);
  EXPECT_FALSE(truth.segment_free(c.q_rack, c.q_valve, 0.01));
  // The map saw the box: the same line collides with the voxels too, and the ends are free.
  CollisionChecker mapped(c.chain, arm_with_gripper(c.chain, 0.01), c.map->octree());
  EXPECT_FALSE(mapped.segment_free(c.q_rack, c.q_valve, 0.01));
  EXPECT_FALSE(mapped.in_collision(c.q_rack));
  EXPECT_FALSE(mapped.in_collision(c.q_valve));
}

TEST(PathPlanner, RrtConnectAvoidsTheBox) {
  const Cell& c = cell();
  CollisionChecker mapped(c.chain, arm_with_gripper(c.chain, 0.01), c.map->octree());
  PathPlanner planner(mapped, c.map->octree());
  expect_executable(planner.plan(c.q_rack, c.q_valve, PathMethod::kSampling), c);
}

TEST(PathPlanner, GlobalSearchAvoidsTheBox) {
  const Cell& c = cell();
  CollisionChecker mapped(c.chain, arm_with_gripper(c.chain, 0.01), c.map->octree());
  PathPlannerOptions options;
  options.X_LT = c.X_LT;
  PathPlanner planner(mapped, c.map->octree(), options);
  expect_executable(planner.plan(c.q_rack, c.q_valve, PathMethod::kGlobalSearch), c);
}

TEST(PathPlanner, GoalInsideTheBoxIsAReasonNotAPath) {
  const Cell& c = cell();
  CollisionChecker mapped(c.chain, arm_with_gripper(c.chain, 0.01), c.map->octree());
  PathPlanner planner(mapped, c.map->octree());
  const robot::VectorX q_in = tool_ik(c.chain, c.X_LT, c.X_WB.translation());
  const PathResult r = planner.plan(c.q_rack, q_in);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.reason, "goal configuration in collision");
}

TEST(TimedPath, SynchronizedTrapezoidsMeetTheLimits) {
  // 1 rad on joint 0 and 0.5 rad on joint 1 at 2 rad/s and 4 rad/s^2: joint 0 reaches 2 rad/s
  // after 0.5 s and 0.5 rad, so the profile is a triangle of exactly 1 s (v^2/a = 1 rad = d);
  // joint 1 follows it at half the rates.
  const robot::VectorX v = robot::VectorX::Constant(2, 2.0);
  const robot::VectorX a = robot::VectorX::Constant(2, 4.0);
  const TimedPath path({robot::VectorX::Zero(2), (robot::VectorX(2) << 1.0, 0.5).finished()}, v, a);
  EXPECT_NEAR(path.duration(), 1.0, 1e-12);
  EXPECT_NEAR(path.velocity(0.5)[0], 2.0, 1e-12);
  EXPECT_NEAR(path.velocity(0.5)[1], 1.0, 1e-12);  // synchronized: half the distance, half speed
  EXPECT_NEAR(path.position(0.5)[0], 0.5, 1e-12);
  EXPECT_NEAR(path.position(1.0)[1], 0.5, 1e-12);
  // 3 rad: 0.5 s up, 1 s cruising 2 rad, 0.5 s down: 2 s.
  const TimedPath longer({robot::VectorX::Zero(2), (robot::VectorX(2) << 3.0, 0.0).finished()}, v,
                         a);
  EXPECT_NEAR(longer.duration(), 2.0, 1e-12);
}

}  // namespace
}  // namespace maintbot::motion
