// The transfer planner's voxel map follows the world the run makes (issue 8): a part that has left
// its place frees the space it took, one put into storage blocks the space it now takes, and the
// parts that stay keep their voxels.
#include "maintbot/execution/transfer_planner.hpp"

#include <gtest/gtest.h>

#include "maintbot/model/loader.hpp"
#include "maintbot/robot/test/facing_ik.hpp"
#include "maintbot/sim/arm_kinematics.hpp"

namespace maintbot::execution {
namespace {

model::Assembly scenario(const std::string& name) {
  return model::load_assembly(std::string(MAINTBOT_SOURCE_DIR) + "/scenarios/" + name +
                              "/assembly.yaml");
}

// The flange pointing down as at home, the arm's yaw towards p.
robot::VectorX flange_down_at(const robot::Kinematics& kin, const Vector3& p) {
  const Pose X_LF = kin.frame_on_last_link(robot::ArmFrame::kFlange);
  const robot::test::FacingIk ik = robot::test::facing_ik(kin, X_LF, p);
  EXPECT_LT(pose_error(kin.forward(ik.q, X_LF), ik.X_WG).norm(), 1e-6) << p.transpose();
  return ik.q;
}

// Valve cell: the map holds every component's box at its prior pose (a perfect survey; the
// rendered one is tested in perceived_trial_test.cpp). The flange 1 cm above the valve block's
// top is in collision with it (the arm's links are padded by 3 cm) but 6 cm above the manifold;
// as high above the valve's empty storage place it is free.
TEST(TransferMap, RemovedPartFreesItsSpaceAndAStoredOneBlocksItsPlace) {
  const model::Assembly a = scenario("valve");
  const robot::SerialChain chain = sim::load_arm_kinematics(sim::default_arm_mjcf_path());
  auto map = std::make_shared<perception::VoxelMap>();
  for (std::size_t i = 0; i < a.components().size(); ++i) {
    map->fill(bounds_of(component_box(a.component(i), a.X_WC(i)), 0.005));
  }
  TransferPlanner planner(chain, map, {});
  const std::size_t valve = *a.find_component("valve");
  const Pose X_WS = *a.component(valve).X_WS;
  const Vector3 p_above_valve = a.X_WC(valve).translation() + Vector3(0, 0, 0.035);
  const Vector3 p_above_storage = X_WS.translation() + Vector3(0, 0, 0.035);
  const robot::VectorX q_valve = flange_down_at(chain, p_above_valve);
  const robot::VectorX q_storage = flange_down_at(chain, p_above_storage);
  const robot::VectorX& q_home = robot::test::kLwa4pHome;

  skills::WorldState world = skills::WorldState::nominal(a, Pose::Identity());
  EXPECT_EQ(planner.sync_world(a, world), 0u);  // the world the map shows
  EXPECT_TRUE(planner.checker().in_collision(q_valve));
  EXPECT_FALSE(planner.checker().in_collision(q_storage));
  const std::vector<KnownBox> none;
  EXPECT_TRUE(planner.plan(q_home, q_storage, {}, none).success);

  // Hose and screws go to storage: the valve block's voxels stay.
  for (const char* name : {"hose", "screw_1", "screw_2"}) {
    const std::size_t i = *a.find_component(name);
    world.objects[i].status = skills::ObjectStatus::kStored;
    world.objects[i].X_WC = *a.component(i).X_WS;
  }
  EXPECT_EQ(planner.sync_world(a, world), 3u);
  EXPECT_TRUE(planner.checker().in_collision(q_valve));

  // The valve block in the gripper: its place is free, ...
  world.objects[valve].status = skills::ObjectStatus::kHeld;
  EXPECT_EQ(planner.sync_world(a, world), 1u);
  EXPECT_FALSE(planner.checker().in_collision(q_valve));
  EXPECT_EQ(planner.sync_world(a, world), 0u);  // nothing changed since

  // ... and put down in storage it blocks the configuration above its storage place.
  world.objects[valve].status = skills::ObjectStatus::kStored;
  world.objects[valve].X_WC = X_WS;
  EXPECT_EQ(planner.sync_world(a, world), 1u);
  EXPECT_TRUE(planner.checker().in_collision(q_storage));
  const motion::PathResult blocked = planner.plan(q_home, q_storage, {}, none);
  EXPECT_FALSE(blocked.success);
  EXPECT_EQ(blocked.reason, "goal configuration in collision");
  EXPECT_FALSE(planner.checker().in_collision(q_valve));
  EXPECT_EQ(planner.map_updates(), 5u);
}

}  // namespace
}  // namespace maintbot::execution
