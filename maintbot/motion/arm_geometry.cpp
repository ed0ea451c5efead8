#include "maintbot/motion/arm_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace maintbot::motion {
namespace {

Pose at(const Vector3& p) {
  Pose X = Pose::Identity();
  X.translation() = p;
  return X;
}

// A capsule between two points of link `link` (MJCF fromto), the segment along its z.
LinkShape capsule(int link, const Vector3& a, const Vector3& b, double radius) {
  LinkShape s;
  s.link = link;
  s.kind = ShapeKind::kCapsule;
  s.radius = radius;
  s.length = (b - a).norm();
  s.X_LS = at(0.5 * (a + b));
  s.X_LS.linear() =
      Eigen::Quaterniond::FromTwoVectors(Vector3::UnitZ(), (b - a).normalized()).toRotationMatrix();
  return s;
}

LinkShape cylinder(int link, const Vector3& centre, double radius, double half_length) {
  LinkShape s;
  s.link = link;
  s.kind = ShapeKind::kCylinder;
  s.radius = radius;
  s.length = 2.0 * half_length;
  s.X_LS = at(centre);
  return s;
}

}  // namespace

std::vector<LinkShape> lwa4p_link_shapes(double padding) {
  // Numbers of lwa4p.xml: geom sizes are MuJoCo half-lengths.
  std::vector<LinkShape> shapes{
      capsule(2, Vector3(0, 0.05, 0), Vector3(0, 0.30, 0), 0.05),   // upper arm
      cylinder(3, Vector3::Zero(), 0.055, 0.06),                    // elbow
      capsule(4, Vector3(0, 0, 0.07), Vector3(0, 0, 0.24), 0.045),  // forearm
      cylinder(5, Vector3::Zero(), 0.045, 0.05),                    // wrist
      cylinder(6, Vector3(0, 0, 0.055), 0.04, 0.03),                // wrist flange housing
      cylinder(6, Vector3(0, 0, 0.105), 0.035, 0.01),               // flange
  };
  LinkShape camera;
  camera.link = 6;
  camera.kind = ShapeKind::kBox;
  camera.X_LS = at(Vector3(0.075, 0, 0.05));
  camera.box_size = Vector3(0.03, 0.06, 0.024);
  shapes.push_back(camera);
  return padded(std::move(shapes), padding);
}

std::vector<LinkShape> padded(std::vector<LinkShape> shapes, double padding) {
  for (LinkShape& s : shapes) {
    s.radius += padding;
    s.box_size += Vector3::Constant(2.0 * padding);
  }
  return shapes;
}

LinkShape held_box(const robot::Kinematics& kinematics, const Vector3& size, double z_low_F,
                   double padding, int dof) {
  LinkShape s;
  s.link = dof;
  s.kind = ShapeKind::kBox;
  s.box_size = size + Vector3::Constant(2.0 * padding);
  s.X_LS = kinematics.frame_on_last_link(robot::ArmFrame::kFlange) *
           at(Vector3(0, 0, z_low_F + 0.5 * size.z()));
  return s;
}

void link_poses(const robot::SerialChain& chain, const robot::VectorX& q, std::vector<Pose>& X_WL) {
  const auto& joints = chain.joints();
  X_WL.resize(joints.size());
  Pose X_WP = chain.base();
  for (std::size_t i = 0; i < joints.size(); ++i) {
    Pose motion = Pose::Identity();
    const double qi = q[static_cast<Eigen::Index>(i)];
    if (joints[i].type == robot::JointType::kRevolute) {
      motion.linear() = Eigen::AngleAxisd(qi, joints[i].axis_J).toRotationMatrix();
    } else {
      motion.translation() = qi * joints[i].axis_J;
    }
    X_WP = X_WP * joints[i].X_PJ * motion;
    X_WL[i] = X_WP;
  }
}

double lowest_point_z(const LinkShape& shape, const Pose& X_WS) {
  const Eigen::Matrix3d& R = X_WS.linear();
  const double centre = X_WS.translation().z();
  if (shape.kind == ShapeKind::kBox) {
    double half_height = 0.0;
    for (int k = 0; k < 3; ++k) half_height += 0.5 * std::abs(R(2, k)) * shape.box_size[k];
    return centre - half_height;
  }
  const double axis_z = std::abs(R(2, 2));
  // A capsule's caps are spheres; a cylinder's rim reaches down by r sin(tilt).
  const double across = shape.kind == ShapeKind::kCapsule
                            ? shape.radius
                            : shape.radius * std::sqrt(std::max(0.0, 1.0 - axis_z * axis_z));
  return centre - 0.5 * shape.length * axis_z - across;
}

double lowest_link_clearance(const robot::SerialChain& chain, std::span<const LinkShape> shapes,
                             const robot::VectorX& q) {
  std::vector<Pose> X_WL;
  link_poses(chain, q, X_WL);
  double lowest = std::numeric_limits<double>::infinity();
  for (const LinkShape& s : shapes) {
    if (s.link < 2) continue;
    lowest = std::min(lowest,
                      lowest_point_z(s, X_WL[static_cast<std::size_t>(s.link - 1)] * s.X_LS));
  }
  return lowest - chain.base().translation().z();
}

}  // namespace maintbot::motion
