#include "maintbot/robot/robot_interface.hpp"

#include <cmath>

namespace maintbot::robot {

Pose RobotInterface::tcp_pose() const {
  const Kinematics& kin = kinematics();
  return kin.forward(joint_positions(),
                     kin.frame_on_last_link(ArmFrame::kFlange) * tool_status().X_FT);
}

Pose RobotInterface::camera_pose() const {
  return kinematics().forward(joint_positions(), ArmFrame::kCamera);
}

void RobotInterface::tcp_jacobian(Matrix6X& J) const {
  const Kinematics& kin = kinematics();
  kin.jacobian(joint_positions(), kin.frame_on_last_link(ArmFrame::kFlange) * tool_status().X_FT,
               J);
}

void RobotInterface::camera_jacobian(Matrix6X& J) const {
  kinematics().jacobian(joint_positions(), ArmFrame::kCamera, J);
}

void RobotInterface::run_for(double seconds) {
  const auto cycles = static_cast<long>(std::lround(seconds / control_period_s()));
  for (long i = 0; i < cycles; ++i) step();
}

}  // namespace maintbot::robot
