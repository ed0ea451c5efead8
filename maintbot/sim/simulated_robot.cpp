// SimulatedRobot: construction, the arm, the RobotInterface methods and the control cycle. The
// tools, threads, sensors, snapshot and ground truth live in files of their own
// (detail/simulated_robot_impl.hpp lists them).
#include "maintbot/sim/simulated_robot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "maintbot/core/error.hpp"
#include "maintbot/sim/arm_kinematics.hpp"
#include "maintbot/sim/detail/arm_chain.hpp"
#include "maintbot/sim/detail/mujoco_access.hpp"
#include "maintbot/sim/detail/replay_recorder.hpp"
#include "maintbot/sim/detail/simulated_robot_impl.hpp"

namespace maintbot::sim {
namespace {

// The trial guard's first line (issue 17). MuJoCo 2.2.2 answers a diverged step (a NaN or an
// exploding acceleration) by resetting mjData with a warning, and the arm would then go on from
// its start as if nothing had happened, for as long as the run's time-outs allow. A diverged
// step, a state that is not finite or a body faster than any motion in the cell ends the run
// with a SimulationError instead, decided on simulated quantities only.
constexpr double kMaxSpeed = 200.0;  // m/s or rad/s of any joint; the bit turns at 6 rad/s

int diverged_steps(const mjData* d) {
  return d->warning[mjWARN_BADQPOS].number + d->warning[mjWARN_BADQVEL].number +
         d->warning[mjWARN_BADQACC].number;
}

void check_stable(const mjModel* m, const mjData* d, int diverged_before, double t_before) {
  if (diverged_steps(d) != diverged_before) {
    throw SimulationError(fmt::format(
        "the simulation went unstable at t = {:.3f} s (MuJoCo found the state or its "
        "acceleration not finite and reset it)",
        t_before));
  }
  for (int i = 0; i < m->nv; ++i) {
    if (!std::isfinite(d->qvel[i]) || std::abs(d->qvel[i]) > kMaxSpeed) {
      throw SimulationError(
          fmt::format("the simulation went unstable at t = {:.3f} s: degree of freedom {} moves "
                      "at {} (limit {} m/s or rad/s)",
                      t_before, i, d->qvel[i], kMaxSpeed));
    }
  }
}

}  // namespace

namespace {

using robot::VectorX;

int find_id(const mjModel* m, mjtObj type, const std::string& name) {
  return mj_name2id(m, type, name.c_str());
}

}  // namespace

void SimulatedRobot::Impl::resolve() {
  const mjModel* m = model.get();
  const int n = ::maintbot::sim::arm_dof(m);
  for (int i = 1; i <= n; ++i) {
    const int j = require_id(m, mjOBJ_JOINT, fmt::format("j{}", i));
    arm_qpos.push_back(m->jnt_qposadr[j]);
    arm_dof.push_back(m->jnt_dofadr[j]);
    arm_actuator.push_back(require_id(m, mjOBJ_ACTUATOR, fmt::format("a{}", i)));
    wrist_body = m->jnt_bodyid[j];
  }
  flange_body = require_id(m, mjOBJ_BODY, kFlangeBody);
  flange_site = require_id(m, mjOBJ_SITE, kFlangeSite);
  camera = require_id(m, mjOBJ_CAMERA, kWristCamera);
  ft_site = require_id(m, mjOBJ_SITE, kForceTorqueSite);

  for (const ComponentLayout& c : layout.components) {
    const std::string body = "c_" + c.name;
    names.push_back(c.name);
    Component info;
    info.body = require_id(m, mjOBJ_BODY, body);
    info.head_site = find_id(m, mjOBJ_SITE, body + "_head");
    if (c.thread) {
      Thread t;
      auto qadr = [&](const char* axis) {
        return m->jnt_qposadr[require_id(m, mjOBJ_JOINT, body + "_" + axis)];
      };
      t.tx_qpos = qadr("tx");
      t.ty_qpos = qadr("ty");
      t.tz_qpos = qadr("tz");
      t.rx_qpos = qadr("rx");
      t.ry_qpos = qadr("ry");
      t.rz_qpos = qadr("rz");
      t.tz_joint = require_id(m, mjOBJ_JOINT, body + "_tz");
      t.rz_joint = require_id(m, mjOBJ_JOINT, body + "_rz");
      t.rz_dof = m->jnt_dofadr[t.rz_joint];
      t.eq_thread = require_id(m, mjOBJ_EQUALITY, body + "_thread");
      const char* locks[4] = {"tx", "ty", "rx", "ry"};
      for (int k = 0; k < 4; ++k) {
        t.eq_locks[static_cast<std::size_t>(k)] =
            require_id(m, mjOBJ_EQUALITY, body + "_lock_" + locks[k]);
      }
      t.pitch = c.thread->pitch_m;
      t.c1 = c.thread->pitch_m / (2.0 * std::numbers::pi);
      t.length = c.thread->thread_length_m;
      t.friction = c.thread->friction_torque_nm;
      info.thread = t;
    }
    if (c.retention_force_n > 0.0) {
      info.eq_retain = require_id(m, mjOBJ_EQUALITY, body + "_retain");
      info.retain_holder_body = m->eq_obj1id[info.eq_retain];
      info.X_HC_seated = read_relpose(m->eq_data + mjNEQDATA * info.eq_retain);
      info.retained = m->eq_active[info.eq_retain] != 0;
    }
    components.push_back(info);
  }
  for (const ToolLayout& t : layout.tools) {
    Tool tool;
    tool.layout = t;
    const std::string body = "tool_" + t.name;
    tool.body = require_id(m, mjOBJ_BODY, body);
    tool.coupling_site = require_id(m, mjOBJ_SITE, body + "_coupling");
    tool.eq_mount = require_id(m, mjOBJ_EQUALITY, "mount_" + t.name);
    if (t.type == ToolType::kGripper) {
      const char* sides[2] = {"l", "r"};
      for (std::size_t k = 0; k < 2; ++k) {
        const int j = require_id(m, mjOBJ_JOINT, body + "_finger_" + sides[k]);
        tool.finger_qpos[k] = m->jnt_qposadr[j];
        tool.finger_dof[k] = m->jnt_dofadr[j];
        tool.finger_actuator[k] =
            require_id(m, mjOBJ_ACTUATOR, body + "_finger_" + sides[k] + "_motor");
        tool.pad_geom[k] = require_id(m, mjOBJ_GEOM, body + "_pad_" + sides[k]);
      }
    } else {
      tool.bit_body = require_id(m, mjOBJ_BODY, body + "_bit");
      const int spin = require_id(m, mjOBJ_JOINT, body + "_bit_spin");
      tool.bit_spin_qpos = m->jnt_qposadr[spin];
      tool.bit_spin_dof = m->jnt_dofadr[spin];
      tool.bit_actuator = require_id(m, mjOBJ_ACTUATOR, body + "_bit_motor");
      tool.tip_site = require_id(m, mjOBJ_SITE, body + "_tip");
    }
    for (const ComponentLayout& c : layout.components) {
      tool.eq_bit.push_back(find_id(m, mjOBJ_EQUALITY, "bit_" + t.name + "_" + c.name));
      tool.eq_spin.push_back(find_id(m, mjOBJ_EQUALITY, "spin_" + t.name + "_" + c.name));
    }
    tools.push_back(std::move(tool));
  }
}

void SimulatedRobot::Impl::read_arm() noexcept {
  for (std::size_t i = 0; i < arm_qpos.size(); ++i) {
    q[static_cast<Eigen::Index>(i)] = data->qpos[arm_qpos[i]];
    qd[static_cast<Eigen::Index>(i)] = data->qvel[arm_dof[i]];
  }
}

SimulatedRobot::SimulatedRobot(const CellDescription& cell, SimConfig config)
    : impl_(std::make_unique<Impl>()), truth_(std::make_unique<Truth>(*impl_)) {
  Impl& s = *impl_;
  s.layout = cell.layout;
  s.config = std::move(config);
  s.model = compile_mjcf(cell.mjcf, cell.layout.name + "/cell.xml");
  s.chain = std::make_unique<robot::SerialChain>(arm_chain_from_model(s.model.get()));
  if (s.config.acceleration_stated) {
    const robot::SerialChain& c = *s.chain;
    robot::JointLimits limits = c.limits();
    limits.acceleration = robot::VectorX::Constant(c.dof(), s.config.max_acceleration);
    s.chain = std::make_unique<robot::SerialChain>(
        c.base(), c.joints(), std::move(limits), c.frame_on_last_link(robot::ArmFrame::kFlange),
        c.frame_on_last_link(robot::ArmFrame::kCamera),
        c.frame_on_last_link(robot::ArmFrame::kForceTorque));
  }
  s.dt = s.model->opt.timestep;
  // Pinhole intrinsics from the scenario: MuJoCo renders with a vertical field of view.
  const int cam = require_id(s.model.get(), mjOBJ_CAMERA, kWristCamera);
  s.model->cam_fovy[cam] =
      2.0 * std::atan(0.5 * s.layout.camera.height / s.layout.camera.fy) * 180.0 / std::numbers::pi;
  s.data.reset(mj_makeData(s.model.get()));
  s.before_step.qpos.resize(static_cast<std::size_t>(s.model->nq));
  s.before_step.qvel.resize(static_cast<std::size_t>(s.model->nv));
  s.before_step.act.resize(static_cast<std::size_t>(s.model->na));
  s.before_step.qacc_warmstart.resize(static_cast<std::size_t>(s.model->nv));
  s.resolve();
  s.rng.seed(s.config.seed);
  s.camera_period_steps =
      std::max(1, static_cast<int>(std::lround(1.0 / (s.layout.camera_rate_hz * s.dt))));
  std::size_t markers = 0;
  for (const ComponentLayout& c : s.layout.components) markers += c.markers_C.size();
  s.frame.points.reserve(markers);
  const int n = s.chain->dof();
  s.q = VectorX::Zero(n);
  s.qd = VectorX::Zero(n);
  s.tau = VectorX::Zero(n);
  s.qd_command = VectorX::Zero(n);

  const VectorX q0 = s.config.q_initial.value_or(s.layout.q_home);
  if (q0.size() != n) {
    throw InputError({}, fmt::format("initial joint vector needs {} values, one per arm joint", n));
  }
  for (int i = 0; i < n; ++i) s.data->qpos[s.arm_qpos[static_cast<std::size_t>(i)]] = q0[i];
  // Open grippers at the start.
  for (const Impl::Tool& tool : s.tools) {
    if (tool.layout.type != ToolType::kGripper) continue;
    for (const int adr : tool.finger_qpos) s.data->qpos[adr] = 0.5 * tool.layout.max_opening_m;
  }
  mj_forward(s.model.get(), s.data.get());
  if (!s.config.initial_tool.empty()) {
    auto it = std::find_if(s.tools.begin(), s.tools.end(), [&](const Impl::Tool& t) {
      return t.layout.name == s.config.initial_tool;
    });
    if (it == s.tools.end()) throw InputError({}, "no tool named '" + s.config.initial_tool + "'");
    // Initial condition: the tool's coupling face on the flange face.
    const Pose X_WK = s.site_pose(s.flange_site);
    const int qadr = s.model->jnt_qposadr[s.model->body_jntadr[it->body]];
    const Eigen::Quaterniond quat(X_WK.linear());
    for (int k = 0; k < 3; ++k) s.data->qpos[qadr + k] = X_WK.translation()[k];
    s.data->qpos[qadr + 3] = quat.w();
    s.data->qpos[qadr + 4] = quat.x();
    s.data->qpos[qadr + 5] = quat.y();
    s.data->qpos[qadr + 6] = quat.z();
    s.model->eq_active[it->eq_mount] = 1;
    s.mounted = static_cast<int>(it - s.tools.begin());
    mj_forward(s.model.get(), s.data.get());
  }
  s.apply_faults();

  // Cascade gains from the joint-space inertia at the start (armature included).
  std::vector<mjtNum> M(static_cast<std::size_t>(s.model->nv) * s.model->nv);
  mj_fullM(s.model.get(), M.data(), s.data->qM);
  VectorX inertia(n);
  for (std::size_t i = 0; i < s.arm_dof.size(); ++i) {
    inertia[static_cast<Eigen::Index>(i)] =
        M[static_cast<std::size_t>(s.arm_dof[i]) * s.model->nv + s.arm_dof[i]];
  }
  s.cascade.configure(s.config.cascade_gains
                          ? *s.config.cascade_gains
                          : cascade_gains_for_inertia(inertia, s.config.velocity_bandwidth),
                      s.chain->limits(), s.dt, s.config.max_acceleration);
  s.read_arm();
  // qfrc_bias at rest is the gravity torque the drives take over from the brakes.
  VectorX tau_hold(n);
  for (std::size_t i = 0; i < s.arm_dof.size(); ++i) {
    tau_hold[static_cast<Eigen::Index>(i)] = s.data->qfrc_bias[s.arm_dof[i]];
  }
  s.cascade.reset(s.q, tau_hold);
  s.update_force_torque();
}

SimulatedRobot::~SimulatedRobot() = default;

const robot::Kinematics& SimulatedRobot::kinematics() const noexcept { return *impl_->chain; }
std::span<const std::string> SimulatedRobot::component_names() const noexcept {
  return impl_->names;
}
const robot::CameraIntrinsics& SimulatedRobot::camera_intrinsics() const noexcept {
  return impl_->layout.camera;
}
double SimulatedRobot::control_period_s() const noexcept { return impl_->dt; }
double SimulatedRobot::time_s() const noexcept { return impl_->data->time; }
const robot::VectorX& SimulatedRobot::joint_positions() const noexcept { return impl_->q; }
const CellLayout& SimulatedRobot::layout() const noexcept { return impl_->layout; }
const mjModel* MujocoAccess::model(const SimulatedRobot& robot) noexcept {
  return robot.impl_->model.get();
}
mjData* MujocoAccess::data(const SimulatedRobot& robot) noexcept { return robot.impl_->data.get(); }

void SimulatedRobot::read_joint_state(robot::JointState& out) const {
  out.time_s = impl_->data->time;
  out.q = impl_->q;
  out.qd = impl_->qd;
  out.tau = impl_->tau;
}

Wrench SimulatedRobot::wrist_wrench() const noexcept { return impl_->wrench; }

bool SimulatedRobot::read_camera(robot::CameraFrame& out) const {
  if (!impl_->have_frame) return false;
  out.time_s = impl_->frame.time_s;
  out.sequence = impl_->frame.sequence;
  out.X_WC = impl_->frame.X_WC;
  out.points.assign(impl_->frame.points.begin(), impl_->frame.points.end());
  return true;
}

robot::CommandResult SimulatedRobot::command_joint_velocity(const robot::VectorX& qd) noexcept {
  if (qd.size() != impl_->q.size() || !qd.allFinite()) return robot::CommandResult::kRejected;
  impl_->qd_command = qd;
  return robot::CommandResult::kAccepted;
}

void SimulatedRobot::step() {
  Impl& s = *impl_;
  s.read_arm();
  (void)s.cascade.update(s.q, s.qd, s.qd_command, s.tau);
  for (std::size_t i = 0; i < s.arm_actuator.size(); ++i)
    s.data->ctrl[s.arm_actuator[i]] = s.tau[static_cast<Eigen::Index>(i)];
  s.control_tools();
  s.remember_step_input();
  const double t_before = s.data->time;
  const int diverged_before = diverged_steps(s.data.get());
  mj_step(s.model.get(), s.data.get());
  ++s.step_count;
  check_stable(s.model.get(), s.data.get(), diverged_before, t_before);
  s.read_arm();
  s.update_force_torque();
  if (s.mounted >= 0) {
    Impl::Tool& tool = s.tools[static_cast<std::size_t>(s.mounted)];
    if (tool.layout.type == ToolType::kGripper) {
      s.update_gripper(tool);
    } else {
      s.update_screwdriver(tool);
    }
  }
  s.update_threads();
  s.update_retention();
  s.update_camera();
  if (s.recorder) s.recorder->sample(s.model.get(), s.data.get());
}

void SimulatedRobot::start_recording(double rate_hz) {
  impl_->recorder = std::make_unique<ReplayRecorder>(impl_->model.get(), rate_hz);
  impl_->recorder->sample(impl_->model.get(), impl_->data.get());
}

Recording SimulatedRobot::take_recording() {
  return impl_->recorder ? impl_->recorder->take() : Recording{};
}

const GroundTruth& SimulatedRobot::truth() const noexcept { return *truth_; }

void SimulatedRobot::set_faults(const SimFaults& faults) {
  impl_->config.faults = faults;
  impl_->apply_faults();
}

}  // namespace maintbot::sim
