#include "maintbot/sim/arm_kinematics.hpp"

#include <cmath>
#include <filesystem>
#include <vector>

#include "maintbot/core/data_dir.hpp"
#include "maintbot/core/error.hpp"
#include "maintbot/sim/detail/arm_chain.hpp"

namespace maintbot::sim {
namespace {

// Pose from a MuJoCo position and row-major 3x3 rotation matrix.
Pose pose_of(const double* pos, const double* mat) {
  Pose X = Pose::Identity();
  X.translation() = Vector3(pos[0], pos[1], pos[2]);
  X.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(mat);
  return X;
}

Pose body_pose_W(const mjData* d, int body) {
  return pose_of(d->xpos + 3 * body, d->xmat + 9 * body);
}

}  // namespace

robot::SerialChain arm_chain_from_model(const mjModel* m, double velocity_limit) {
  DataPtr d(mj_makeData(m));
  mj_kinematics(m, d.get());
  mj_comPos(m, d.get());
  mj_camlight(m, d.get());  // camera poses are not part of mj_kinematics

  const auto n = static_cast<Eigen::Index>(kArmJoints.size());
  std::vector<robot::ChainJoint> joints;
  robot::JointLimits limits{robot::VectorX(n), robot::VectorX(n),
                            robot::VectorX::Constant(n, velocity_limit), robot::VectorX(n)};
  Pose X_WB = Pose::Identity();
  Pose X_WP = Pose::Identity();
  int last_body = -1;
  for (Eigen::Index i = 0; i < n; ++i) {
    const char* name = kArmJoints[static_cast<std::size_t>(i)];
    const int j = require_id(m, mjOBJ_JOINT, name);
    const int body = m->jnt_bodyid[j];
    if (m->jnt_type[j] != mjJNT_HINGE && m->jnt_type[j] != mjJNT_SLIDE) {
      throw InputError({}, "arm joint must be a hinge or slide", name);
    }
    if (mju_norm3(m->jnt_pos + 3 * j) > 1e-12 || std::abs(m->qpos0[m->jnt_qposadr[j]]) > 1e-12) {
      throw InputError({}, "arm joint needs its anchor at the body origin and zero reference",
                       name);
    }
    if (i == 0) {
      X_WB = body_pose_W(d.get(), m->body_parentid[body]);
      X_WP = X_WB;
    }
    const Pose X_WJ = body_pose_W(d.get(), body);
    robot::ChainJoint joint;
    joint.name = name;
    joint.X_PJ = X_WP.inverse() * X_WJ;
    joint.axis_J = Vector3(m->jnt_axis[3 * j], m->jnt_axis[3 * j + 1], m->jnt_axis[3 * j + 2]);
    joint.type =
        m->jnt_type[j] == mjJNT_HINGE ? robot::JointType::kRevolute : robot::JointType::kPrismatic;
    joints.push_back(joint);
    limits.lower[i] = m->jnt_range[2 * j];
    limits.upper[i] = m->jnt_range[2 * j + 1];
    const int a = require_id(m, mjOBJ_ACTUATOR, kArmActuators[static_cast<std::size_t>(i)]);
    limits.effort[i] = m->actuator_ctrlrange[2 * a + 1];
    X_WP = X_WJ;
    last_body = body;
  }
  const Pose X_LW = body_pose_W(d.get(), last_body).inverse();
  const int flange = require_id(m, mjOBJ_SITE, kFlangeSite);
  const Pose X_LF = X_LW * pose_of(d->site_xpos + 3 * flange, d->site_xmat + 9 * flange);
  const int site = require_id(m, mjOBJ_SITE, kForceTorqueSite);
  const Pose X_LS = X_LW * pose_of(d->site_xpos + 3 * site, d->site_xmat + 9 * site);
  const int cam = require_id(m, mjOBJ_CAMERA, kWristCamera);
  Pose X_LC = X_LW * pose_of(d->cam_xpos + 3 * cam, d->cam_xmat + 9 * cam);
  // MuJoCo cameras look along -z with y up; the optical frame looks along +z with y down.
  X_LC.linear() = X_LC.linear() * Eigen::AngleAxisd(M_PI, Vector3::UnitX()).toRotationMatrix();
  return robot::SerialChain(X_WB, std::move(joints), std::move(limits), X_LF, X_LC, X_LS);
}

robot::SerialChain load_arm_kinematics(const std::string& mjcf_path) {
  const std::filesystem::path path(mjcf_path);
  MjcfSource source{path.filename().string(),
                    {{path.filename().string(), read_text_file(mjcf_path)}}};
  const ModelPtr m = compile_mjcf(source, mjcf_path);
  return arm_chain_from_model(m.get(), kLwa4pVelocityLimit);
}

std::string default_arm_mjcf_path() { return default_arm_file().string(); }

}  // namespace maintbot::sim
