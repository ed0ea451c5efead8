#include "maintbot/sim/simulated_robot.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <sstream>
#include <type_traits>

#include "maintbot/core/error.hpp"
#include "maintbot/sim/arm_kinematics.hpp"
#include "maintbot/sim/detail/arm_chain.hpp"
#include "maintbot/sim/detail/mujoco_access.hpp"
#include "maintbot/sim/detail/replay_recorder.hpp"
#include "maintbot/sim/detail/simulated_robot_impl.hpp"

namespace maintbot::sim {
namespace {

using robot::VectorX;

int find_id(const mjModel* m, mjtObj type, const std::string& name) {
  return mj_name2id(m, type, name.c_str());
}

}  // namespace

// --- construction and the arm --------------------------------------------------------------------
void SimulatedRobot::Impl::resolve() {
  const mjModel* m = model.get();
  for (std::size_t i = 0; i < 6; ++i) {
    const int j = require_id(m, mjOBJ_JOINT, kArmJoints[i]);
    arm_qpos[i] = m->jnt_qposadr[j];
    arm_dof[i] = m->jnt_dofadr[j];
    arm_actuator[i] = require_id(m, mjOBJ_ACTUATOR, kArmActuators[i]);
  }
  flange_body = require_id(m, mjOBJ_BODY, kFlangeBody);
  flange_site = require_id(m, mjOBJ_SITE, kFlangeSite);
  link6_body = require_id(m, mjOBJ_BODY, "link6");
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
      tool.eq_grasp.push_back(find_id(m, mjOBJ_EQUALITY, "grasp_" + t.name + "_" + c.name));
      tool.eq_bit.push_back(find_id(m, mjOBJ_EQUALITY, "bit_" + t.name + "_" + c.name));
      tool.eq_spin.push_back(find_id(m, mjOBJ_EQUALITY, "spin_" + t.name + "_" + c.name));
    }
    tools.push_back(std::move(tool));
  }
}

void SimulatedRobot::Impl::read_arm() noexcept {
  for (std::size_t i = 0; i < 6; ++i) {
    q[static_cast<Eigen::Index>(i)] = data->qpos[arm_qpos[i]];
    qd[static_cast<Eigen::Index>(i)] = data->qvel[arm_dof[i]];
  }
}

// --- snapshot support ----------------------------------------------------------------------------
void SimulatedRobot::Impl::remember_step_input() noexcept {
  const mjModel* m = model.get();
  before_step.time = data->time;
  std::copy_n(data->qpos, m->nq, before_step.qpos.begin());
  std::copy_n(data->qvel, m->nv, before_step.qvel.begin());
  std::copy_n(data->act, m->na, before_step.act.begin());
  std::copy_n(data->qacc_warmstart, m->nv, before_step.qacc_warmstart.begin());
  stepped = true;
}

// --- ground truth
// ---------------------------------------------------------------------------------
int SimulatedRobot::Truth::component_index(const std::string& name) const {
  const auto it = std::find(s_.names.begin(), s_.names.end(), name);
  if (it == s_.names.end()) throw InputError({}, "no component named '" + name + "'", name);
  return static_cast<int>(it - s_.names.begin());
}

Pose SimulatedRobot::Truth::component_pose(int component) const {
  return s_.body_pose(s_.components.at(static_cast<std::size_t>(component)).body);
}

bool SimulatedRobot::Truth::thread_engaged(int component) const {
  const auto& c = s_.components.at(static_cast<std::size_t>(component));
  return c.thread && c.thread->engaged;
}

double SimulatedRobot::Truth::thread_travel_m(int component) const {
  const auto& c = s_.components.at(static_cast<std::size_t>(component));
  return c.thread ? s_.data->qpos[c.thread->tz_qpos] : 0.0;
}

double SimulatedRobot::Truth::thread_turn_rad(int component) const {
  const auto& c = s_.components.at(static_cast<std::size_t>(component));
  return c.thread ? s_.data->qpos[c.thread->rz_qpos] : 0.0;
}

bool SimulatedRobot::Truth::retained(int component) const {
  return s_.components.at(static_cast<std::size_t>(component)).retained;
}

double SimulatedRobot::Truth::contact_force_n() const noexcept {
  const mjModel* m = s_.model.get();
  double mass = m->body_mass[s_.flange_body];
  if (s_.mounted >= 0) {
    mass += m->body_subtreemass[s_.tools[static_cast<std::size_t>(s_.mounted)].body];
  }
  if (s_.held >= 0) mass += m->body_mass[s_.components[static_cast<std::size_t>(s_.held)].body];
  const Vector3 g(m->opt.gravity[0], m->opt.gravity[1], m->opt.gravity[2]);
  const Vector3 f_W = s_.site_pose(s_.ft_site).linear() * s_.filtered_wrench.head<3>();
  return (f_W - mass * g).norm();
}

Pose SimulatedRobot::Truth::site_pose(const std::string& site) const {
  return s_.site_pose(require_id(s_.model.get(), mjOBJ_SITE, site));
}

std::vector<std::string> SimulatedRobot::Truth::contacts_of(const std::string& body) const {
  const mjModel* m = s_.model.get();
  const mjData* d = s_.data.get();
  const int b = require_id(m, mjOBJ_BODY, body);
  std::vector<std::string> out;
  for (int k = 0; k < d->ncon; ++k) {
    const mjContact& c = d->contact[k];
    if (m->geom_bodyid[c.geom1] != b && m->geom_bodyid[c.geom2] != b) continue;
    const char* a = mj_id2name(m, mjOBJ_GEOM, c.geom1);
    const char* z = mj_id2name(m, mjOBJ_GEOM, c.geom2);
    out.push_back(std::string(a ? a : "?") + " - " + (z ? z : "?"));
  }
  return out;
}

SimulatedRobot::SimulatedRobot(const CellDescription& cell, SimConfig config)
    : impl_(std::make_unique<Impl>()), truth_(std::make_unique<Truth>(*impl_)) {
  Impl& s = *impl_;
  s.layout = cell.layout;
  s.config = std::move(config);
  s.model = compile_mjcf(cell.mjcf, cell.layout.name + "/cell.xml");
  s.chain = std::make_unique<robot::SerialChain>(
      arm_chain_from_model(s.model.get(), kLwa4pVelocityLimit));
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
  s.q = VectorX::Zero(6);
  s.qd = VectorX::Zero(6);
  s.tau = VectorX::Zero(6);
  s.qd_command = VectorX::Zero(6);

  const VectorX q0 = s.config.q_initial.value_or(s.layout.q_home);
  if (q0.size() != 6) throw InputError({}, "initial joint vector needs 6 values");
  for (std::size_t i = 0; i < 6; ++i)
    s.data->qpos[s.arm_qpos[i]] = q0[static_cast<Eigen::Index>(i)];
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
  VectorX inertia(6);
  for (std::size_t i = 0; i < 6; ++i) {
    inertia[static_cast<Eigen::Index>(i)] =
        M[static_cast<std::size_t>(s.arm_dof[i]) * s.model->nv + s.arm_dof[i]];
  }
  s.cascade.configure(cascade_gains_for_inertia(inertia, s.config.velocity_bandwidth),
                      s.chain->limits(), s.dt, s.config.max_acceleration);
  s.read_arm();
  // qfrc_bias at rest is the gravity torque the drives take over from the brakes.
  VectorX tau_hold(6);
  for (std::size_t i = 0; i < 6; ++i) {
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
  if (qd.size() != 6 || !qd.allFinite()) return robot::CommandResult::kRejected;
  impl_->qd_command = qd;
  return robot::CommandResult::kAccepted;
}

void SimulatedRobot::step() {
  Impl& s = *impl_;
  s.read_arm();
  (void)s.cascade.update(s.q, s.qd, s.qd_command, s.tau);
  for (std::size_t i = 0; i < 6; ++i)
    s.data->ctrl[s.arm_actuator[i]] = s.tau[static_cast<Eigen::Index>(i)];
  s.control_tools();
  s.remember_step_input();
  mj_step(s.model.get(), s.data.get());
  ++s.step_count;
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

// --- snapshot and restore ----------------------------------------------------------------------
namespace {

constexpr std::string_view kSnapshotMagic = "maintbot-sim-snapshot 4";

// Appends fields to a byte string; SnapshotReader reads them back in the same order.
class SnapshotWriter {
 public:
  template <class T>
  void value(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    out_.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  template <class T>
  void array(const T* p, int n) {
    value(n);
    out_.append(reinterpret_cast<const char*>(p), sizeof(T) * static_cast<std::size_t>(n));
  }
  void text(const std::string& t) {
    value(t.size());
    out_.append(t);
  }
  // Fields that steer the reading (sizes, flags, the format tag).
  template <class T>
  void control(const T& v) {
    value(v);
  }
  void control_text(const std::string& t) { text(t); }
  void vector(const VectorX& v) { array(v.data(), static_cast<int>(v.size())); }
  void pose(const Pose& X) { array(X.data(), 16); }
  void wrench(const Wrench& F) { array(F.data(), 6); }
  [[nodiscard]] std::string take() { return std::move(out_); }

 private:
  std::string out_;
};

// Reads what SnapshotWriter wrote. With `apply` false it only checks that every field is there
// with the sizes this robot has, and changes nothing.
class SnapshotReader {
 public:
  SnapshotReader(const std::string& in, bool apply) : in_(in), apply_(apply) {}

  template <class T>
  void value(T& v) {
    const T read = raw<T>();
    if (apply_) v = read;
  }
  template <class T>
  void array(T* p, int n) {
    if (raw<int>() != n) fail("an array of another size");
    bytes(p, sizeof(T) * static_cast<std::size_t>(n));
  }
  void text(std::string& t) {
    const auto size = raw<std::size_t>();
    if (size > in_.size() - pos_) fail("truncated");
    if (apply_) t.assign(in_, pos_, size);
    pos_ += size;
  }
  void vector(VectorX& v) {
    if (raw<int>() != v.size()) fail("a vector of another size");
    bytes(v.data(), sizeof(double) * static_cast<std::size_t>(v.size()));
  }
  void pose(Pose& X) { array(X.data(), 16); }
  void wrench(Wrench& F) { array(F.data(), 6); }
  // Read whether applying or not: the reading depends on them.
  template <class T>
  void control(T& v) {
    v = raw<T>();
  }
  void control_text(std::string& t) {
    const bool apply = apply_;
    apply_ = true;
    text(t);
    apply_ = apply;
  }
  void finish() const {
    if (pos_ != in_.size()) fail("trailing bytes");
  }

 private:
  template <class T>
  T raw() {
    static_assert(std::is_trivially_copyable_v<T>);
    T v;
    if (sizeof v > in_.size() - pos_) fail("truncated");
    std::memcpy(&v, in_.data() + pos_, sizeof v);
    pos_ += sizeof v;
    return v;
  }
  void bytes(void* p, std::size_t n) {
    if (n > in_.size() - pos_) fail("truncated");
    if (apply_) std::memcpy(p, in_.data() + pos_, n);
    pos_ += n;
  }
  [[noreturn]] static void fail(const std::string& why) {
    throw ScenarioError("simulator snapshot does not fit this cell: " + why);
  }

  const std::string& in_;
  std::size_t pos_ = 0;
  bool apply_;
};

}  // namespace

// Every evolving field, once, in one order, for both directions (`S` is Impl or const Impl).
template <class Archive, class S>
void transfer_state(Archive& ar, S& s) {
  const mjModel* m = s.model.get();
  mjData* d = s.data.get();
  std::string magic(kSnapshotMagic);
  ar.control_text(magic);
  if (magic != kSnapshotMagic) throw ScenarioError("not a simulator snapshot of this version");
  // Sizes first, so a snapshot of another cell is refused before anything is read into place.
  for (int size : {m->nq, m->nv, m->na, m->nu, m->neq, m->njnt, m->nbody, m->nmocap,
                   static_cast<int>(s.components.size()), static_cast<int>(s.tools.size())}) {
    int recorded = size;
    ar.control(recorded);
    if (recorded != size) throw ScenarioError("simulator snapshot of another cell");
  }
  // MuJoCo: state and inputs of the next step, and the state before the last one.
  ar.value(d->time);
  ar.array(d->qpos, m->nq);
  ar.array(d->qvel, m->nv);
  ar.array(d->act, m->na);
  ar.array(d->ctrl, m->nu);
  ar.array(d->qacc_warmstart, m->nv);
  ar.array(d->qfrc_applied, m->nv);
  ar.array(d->xfrc_applied, 6 * m->nbody);
  ar.array(d->mocap_pos, 3 * m->nmocap);
  ar.array(d->mocap_quat, 4 * m->nmocap);
  ar.value(s.stepped);
  ar.value(s.before_step.time);
  ar.array(s.before_step.qpos.data(), m->nq);
  ar.array(s.before_step.qvel.data(), m->nv);
  ar.array(s.before_step.act.data(), m->na);
  ar.array(s.before_step.qacc_warmstart.data(), m->nv);
  // The model fields written at run time (see the header).
  ar.array(s.model->eq_active, m->neq);
  ar.array(s.model->eq_data, mjNEQDATA * m->neq);
  ar.array(s.model->jnt_limited, m->njnt);
  ar.array(s.model->jnt_range, 2 * m->njnt);
  ar.array(s.model->dof_frictionloss, m->nv);
  // Arm, cascade and sensors.
  ar.vector(s.q);
  ar.vector(s.qd);
  ar.vector(s.tau);
  ar.vector(s.qd_command);
  ar.wrench(s.wrench);
  ar.wrench(s.filtered_wrench);
  ar.value(s.wrench_filtered);
  ar.value(s.step_count);
  ar.value(s.have_frame);
  ar.value(s.frames_taken);
  ar.value(s.frame.time_s);
  ar.value(s.frame.sequence);
  ar.pose(s.frame.X_WC);
  std::size_t points = s.frame.points.size();
  ar.control(points);
  if (points > 4096) throw ScenarioError("simulator snapshot with an implausible camera frame");
  std::vector<robot::ImagePoint> frame_points(s.frame.points.begin(), s.frame.points.end());
  frame_points.resize(points);
  for (robot::ImagePoint& p : frame_points) {
    ar.value(p.component);
    ar.value(p.marker);
    ar.array(p.uv.data(), 2);
    ar.value(p.depth_m);
  }
  if constexpr (!std::is_const_v<S>)
    s.frame.points.assign(frame_points.begin(), frame_points.end());
  // Tools, threads, welds, retention.
  ar.value(s.mounted);
  ar.value(s.activity);
  ar.text(s.message);
  ar.value(s.gripper_closed);
  ar.value(s.finger_still_time);
  ar.value(s.settle_opening);
  ar.value(s.held);
  ar.value(s.held_since);
  ar.value(s.slipped);
  ar.value(s.turning);
  ar.value(s.turn_sign);
  ar.value(s.turn_speed);
  ar.value(s.turn_torque_limit);
  ar.value(s.turn_angle_goal);
  ar.value(s.turn_start_angle);
  ar.value(s.bit_integral);
  ar.value(s.bit_torque);
  ar.value(s.stall_time);
  ar.value(s.stalled);
  ar.value(s.turn_direction);
  for (auto& c : s.components) {
    bool threaded = c.thread.has_value();
    ar.control(threaded);
    if (threaded != c.thread.has_value()) throw ScenarioError("simulator snapshot of another cell");
    if (c.thread) {
      ar.value(c.thread->engaged);
      ar.value(c.thread->ran_out);
      ar.value(c.thread->friction);
      for (auto& offset : c.thread->catch_offset) ar.value(offset);
      ar.value(c.thread->catch_rz);
    }
    ar.value(c.retained);
    ar.value(c.retention_armed);
  }
}

SimSnapshot SimulatedRobot::snapshot() const {
  const Impl& s = *impl_;
  SnapshotWriter writer;
  transfer_state(writer, s);
  // The cascade's memory, then the random generators in their standard text form (exact).
  const JointCascade::State cascade = s.cascade.state();
  for (const VectorX* v :
       {&cascade.v_ff, &cascade.q_ref, &cascade.position_integral, &cascade.velocity_integral}) {
    writer.vector(*v);
  }
  std::ostringstream random;
  random << s.rng << ' ' << s.unit_normal << ' ' << s.unit_uniform;
  writer.text(random.str());
  return {writer.take()};
}

void SimulatedRobot::restore(const SimSnapshot& snapshot) {
  Impl& s = *impl_;
  JointCascade::State cascade = s.cascade.state();
  std::string random;
  const auto read = [&](bool apply) {
    SnapshotReader reader(snapshot.bytes, apply);
    transfer_state(reader, s);
    for (VectorX* v :
         {&cascade.v_ff, &cascade.q_ref, &cascade.position_integral, &cascade.velocity_integral}) {
      reader.vector(*v);
    }
    reader.control_text(random);
    reader.finish();
  };
  read(false);  // throws before anything changes
  std::istringstream random_in(random);
  std::mt19937_64 rng;
  std::normal_distribution<double> unit_normal;
  std::uniform_real_distribution<double> unit_uniform;
  random_in >> rng >> unit_normal >> unit_uniform;
  if (!random_in) throw ScenarioError("simulator snapshot with an unreadable random state");
  read(true);
  s.cascade.set_state(cascade);
  s.rng = rng;
  s.unit_normal = unit_normal;
  s.unit_uniform = unit_uniform;

  // mjData's derived quantities (poses, contacts) are those of the state before the last step,
  // as mj_step leaves them: recompute them from it, then put the current state back.
  const mjModel* m = s.model.get();
  mjData* d = s.data.get();
  if (!s.stepped) {
    mj_forward(m, d);
    return;
  }
  const double time = d->time;
  const std::vector<double> qpos(d->qpos, d->qpos + m->nq), qvel(d->qvel, d->qvel + m->nv),
      act(d->act, d->act + m->na), warmstart(d->qacc_warmstart, d->qacc_warmstart + m->nv);
  d->time = s.before_step.time;
  std::copy(s.before_step.qpos.begin(), s.before_step.qpos.end(), d->qpos);
  std::copy(s.before_step.qvel.begin(), s.before_step.qvel.end(), d->qvel);
  std::copy(s.before_step.act.begin(), s.before_step.act.end(), d->act);
  std::copy(s.before_step.qacc_warmstart.begin(), s.before_step.qacc_warmstart.end(),
            d->qacc_warmstart);
  mj_forward(m, d);
  d->time = time;
  std::copy(qpos.begin(), qpos.end(), d->qpos);
  std::copy(qvel.begin(), qvel.end(), d->qvel);
  std::copy(act.begin(), act.end(), d->act);
  std::copy(warmstart.begin(), warmstart.end(), d->qacc_warmstart);
}

}  // namespace maintbot::sim
