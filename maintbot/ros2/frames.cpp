#include "maintbot/ros2/detail/frames.hpp"

#include <Eigen/Geometry>

namespace maintbot::ros2::detail {

CameraInfoMsg camera_info(const robot::CameraIntrinsics& K, const Stamp& stamp) {
  CameraInfoMsg m;
  m.header().stamp(stamp);
  m.header().frame_id(kCameraFrame);
  m.width(static_cast<std::uint32_t>(K.width));
  m.height(static_cast<std::uint32_t>(K.height));
  m.distortion_model("plumb_bob");
  m.d(std::vector<double>(5, 0.0));
  m.k({K.fx, 0.0, K.cx, 0.0, K.fy, K.cy, 0.0, 0.0, 1.0});
  m.r({1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0});
  m.p({K.fx, 0.0, K.cx, 0.0, 0.0, K.fy, K.cy, 0.0, 0.0, 0.0, 1.0, 0.0});
  return m;
}

geometry_msgs::msg::dds_::TransformStamped_ transform(const Pose& X_PC, const char* parent,
                                                      const char* child, const Stamp& stamp) {
  geometry_msgs::msg::dds_::TransformStamped_ t;
  t.header().stamp(stamp);
  t.header().frame_id(parent);
  t.child_frame_id(child);
  t.transform().translation().x(X_PC.translation().x());
  t.transform().translation().y(X_PC.translation().y());
  t.transform().translation().z(X_PC.translation().z());
  const Eigen::Quaterniond q(X_PC.linear());
  t.transform().rotation().x(q.x());
  t.transform().rotation().y(q.y());
  t.transform().rotation().z(q.z());
  t.transform().rotation().w(q.w());
  return t;
}

TfMsg static_frames(const robot::SerialChain& chain) {
  const Pose& X_LF = chain.frame_on_last_link(robot::ArmFrame::kFlange);
  const Pose X_FL = X_LF.inverse();
  const Stamp zero = to_stamp(0.0);
  TfMsg m;
  m.transforms().push_back(transform(chain.base(), kWorldFrame, kBaseFrame, zero));
  m.transforms().push_back(transform(X_FL * chain.frame_on_last_link(robot::ArmFrame::kForceTorque),
                                     kFlangeFrame, kForceTorqueFrame, zero));
  m.transforms().push_back(transform(X_FL * chain.frame_on_last_link(robot::ArmFrame::kCamera),
                                     kFlangeFrame, kCameraFrame, zero));
  return m;
}

TfMsg moving_frames(const robot::SerialChain& chain, const robot::VectorX& q, const Pose& X_FT,
                    const Stamp& stamp) {
  TfMsg m;
  const Pose X_BF = chain.base().inverse() * chain.forward(q, robot::ArmFrame::kFlange);
  m.transforms().push_back(transform(X_BF, kBaseFrame, kFlangeFrame, stamp));
  m.transforms().push_back(transform(X_FT, kFlangeFrame, kTcpFrame, stamp));
  return m;
}

}  // namespace maintbot::ros2::detail
