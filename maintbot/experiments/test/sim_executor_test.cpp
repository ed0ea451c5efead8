#include "maintbot/experiments/sim_executor.hpp"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "maintbot/model/loader.hpp"
#include "maintbot/sim/cell.hpp"
#include "maintbot/sim/simulated_robot.hpp"
#include "maintbot/skills/interpreter.hpp"

namespace maintbot::experiments {
namespace {

TEST(SimExecutor, UnscrewsOneValveScrewAndStoresIt) {
  const model::Assembly a = model::load_assembly(std::string(MAINTBOT_SOURCE_DIR) +
                                                 "/scenarios/valve/assembly.yaml");
  const sim::CellDescription cell =
      sim::build_cell(a, std::string(MAINTBOT_SOURCE_DIR) + "/robots/lwa4p/lwa4p.xml");
  sim::SimulatedRobot robot(cell);
  std::vector<Pose> X_KT;
  for (const model::Tool& t : a.tools()) {
    for (const sim::ToolLayout& l : cell.layout.tools) {
      if (l.name == t.name) X_KT.push_back(l.X_KT);
    }
  }
  ExecutionProfile profile = make_profile("fast");
  SimExecutor executor(a, robot, profile, X_KT);
  double last = -1.0;
  executor.set_observer([&](const CycleSample& c) {
    if (c.t - last < 1.0 && !(c.t > 4.0 && c.t < 4.6 && c.t - last > 0.02)) return;
    last = c.t;
    const Vector3 p = c.X_WT.translation();
    const Vector3 rpy = rpy_from_rotation(c.X_WT.linear());
    std::printf("t=%.1f p=(%.3f %.3f %.3f) rpy=(%.2f %.2f %.2f) V=(%.3f %.3f %.3f) F=(%.1f %.1f %.1f) st=%d\n", c.t, p.x(), p.y(), p.z(), rpy.x(), rpy.y(), rpy.z(), c.V_K[0], c.V_K[1], c.V_K[2], c.F_K[0], c.F_K[1], c.F_K[2], int(c.status));
    const int tcp = mj_name2id(robot.model(), mjOBJ_SITE, "tool_screwdriver_tcp");
    const double* sp = robot.data()->site_xpos + 3 * tcp;
    const Wrench raw = robot.wrist_wrench();
    std::printf("   tool tcp=(%.3f %.3f %.3f) raw F=(%.1f %.1f %.1f) ncon=%d\n", sp[0], sp[1], sp[2], raw[0], raw[1], raw[2], robot.data()->ncon);
    for (int k = 0; k < robot.data()->ncon && c.t > 4.2; ++k) {
      const auto& con = robot.data()->contact[k];
      std::printf("      contact %s - %s dist %.4f\n", mj_id2name(robot.model(), mjOBJ_GEOM, con.geom1), mj_id2name(robot.model(), mjOBJ_GEOM, con.geom2), con.dist);
    }
    robot::JointState js;
    robot.read_joint_state(js);
    std::printf("   q=(%.2f %.2f %.2f %.2f %.2f %.2f)\n", js.q[0], js.q[1], js.q[2], js.q[3], js.q[4], js.q[5]);
  });
  profile.skills.X_WT_home = robot.tcp_pose();
  const skills::Interpreter interpreter(a, profile.skills);
  skills::WorldState world = skills::WorldState::nominal(a, robot.tcp_pose());
  planning::PlanStep s;
  s.mp = planning::Mp::kTwist;
  s.component = *a.find_component("screw_1");
  s.tool = model::ToolKind::kScrewdriver;
  s.direction_W = Vector3::UnitZ();
  s.travel = 0.008;
  s.pitch = 0.0007;
  const planning::Plan plan{planning::PlanSense::kDisassembly, {s}};
  const skills::RunResult r = interpreter.run(plan, executor, world);
  for (const auto& rec : r.log) {
    std::printf("%-10s %-8s %6.2f s  %s %s\n", rec.ap.name.c_str(),
                std::string(skills::to_string(rec.result.outcome)).c_str(),
                rec.t_end - rec.t_start, std::string(skills::to_string(rec.result.signal)).c_str(),
                rec.result.detail.c_str());
  }
  EXPECT_TRUE(r.success) << r.reason;
  const int screw = robot.component_index("screw_1");
  EXPECT_FALSE(robot.thread_engaged(screw));
  EXPECT_LT(translation_distance(robot.component_pose(screw), *a.component(s.component).X_WS),
            0.005);
}

}  // namespace
}  // namespace maintbot::experiments
