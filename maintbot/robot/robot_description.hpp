// A serial arm as a robot file describes it (URDF, robot/urdf_reader.hpp): the links and joints on
// the path from the root link to the tip link (the flange), with limits, inertias and geometry.
// The kinematics (robot::SerialChain) and the simulated arm (sim's MJCF writer) are both made from
// it, so the arm's file stays the one source of its numbers.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "maintbot/core/pose.hpp"
#include "maintbot/robot/kinematics.hpp"

namespace maintbot::robot {

enum class GeometryType { kBox, kCylinder, kSphere, kMesh };

// A collision or visual shape on a link, in the link frame L. A cylinder's axis is its z.
struct LinkGeometry {
  GeometryType type = GeometryType::kBox;
  Pose X_LG = Pose::Identity();
  Vector3 box_size = Vector3::Zero();  // full extents
  double radius = 0.0;                 // cylinder, sphere
  double length = 0.0;                 // cylinder
  std::string mesh_file;               // absolute path of a mesh that exists
  Vector3 mesh_scale = Vector3::Ones();
};

// Mass and rotational inertia about the centre of mass, in the inertia frame I placed by X_LI.
struct LinkInertia {
  double mass = 0.0;  // kg
  Pose X_LI = Pose::Identity();
  Eigen::Matrix3d I_I = Eigen::Matrix3d::Zero();  // kg m^2
};

struct LinkDescription {
  std::string name;
  std::optional<LinkInertia> inertia;
  std::vector<LinkGeometry> collision;
  std::vector<LinkGeometry> visual;
};

// A joint on the path: its child link's frame C sits at X_PC in the parent link's frame P at
// q = 0. Fixed joints are kept (they carry geometry); moving ones are revolute or prismatic
// (a continuous joint is revolute with limits of +-2 pi).
struct JointDescription {
  std::string name;
  bool moving = false;
  JointType type = JointType::kRevolute;
  Pose X_PC = Pose::Identity();
  Vector3 axis_C = Vector3::UnitZ();  // unit
  double lower = 0.0, upper = 0.0;    // rad or m
  double velocity = 0.0;              // rad/s or m/s
  double effort = 0.0;                // N m or N
  double damping = 0.0;               // N m s/rad
  bool continuous = false;
};

struct RobotDescription {
  std::string name;
  std::string file;  // where it was read from (for messages)
  LinkDescription root;
  std::vector<JointDescription> joints;  // root to tip, fixed ones included
  std::vector<LinkDescription> links;    // links[i] is the child of joints[i]; back() is the tip

  [[nodiscard]] int dof() const noexcept;
  [[nodiscard]] JointLimits limits() const;
  // The moving joints with the fixed ones folded into the next joint's X_PJ (chain order).
  [[nodiscard]] std::vector<ChainJoint> chain_joints() const;
  // X_LT: the tip link T in the frame L of the link moved by the last moving joint.
  [[nodiscard]] Pose tip_in_last_moving_link() const;
};

}  // namespace maintbot::robot
