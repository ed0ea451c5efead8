// Snapshot and restore of a SimulatedRobot (the execution journal resumes a run with them): one
// transfer of every evolving field in one order, written by SnapshotWriter and read back by
// SnapshotReader, which checks a snapshot whole before it changes anything.
#include <algorithm>
#include <cstring>
#include <sstream>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "maintbot/core/error.hpp"
#include "maintbot/sim/detail/simulated_robot_impl.hpp"

namespace maintbot::sim {
namespace {

using robot::VectorX;

constexpr std::string_view kSnapshotMagic = "maintbot-sim-snapshot 6";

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
  ar.value(s.finger_setpoint);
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
    ar.value(c.latched_at);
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

// Called before every mj_step: restore() recomputes mjData's derived quantities from this state.
void SimulatedRobot::Impl::remember_step_input() noexcept {
  const mjModel* m = model.get();
  before_step.time = data->time;
  std::copy_n(data->qpos, m->nq, before_step.qpos.begin());
  std::copy_n(data->qvel, m->nv, before_step.qvel.begin());
  std::copy_n(data->act, m->na, before_step.act.begin());
  std::copy_n(data->qacc_warmstart, m->nv, before_step.qacc_warmstart.begin());
  stepped = true;
}

}  // namespace maintbot::sim
