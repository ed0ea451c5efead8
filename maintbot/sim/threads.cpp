// How the cell holds its parts: threads (a screwed part's turn coupled to its advance, run-out and
// catching again, the locks that centre it, thread friction and its fault) and retention (a push-in
// fitting's weld that lets go above its pull-out force and clicks back into its seat).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>

#include "maintbot/sim/detail/simulated_robot_impl.hpp"

namespace maintbot::sim {
namespace {

// Threads: re-engage a free threaded part when it sits on its hole axis within these.
constexpr double kThreadLateralTolerance = 0.0005;  // m
constexpr double kThreadAngleTolerance = 0.035;     // rad, 2 degrees
constexpr double kThreadReengageFraction = 0.3;     // of a pitch below the thread start
// A screw brought back on the bit rests on its hole's entry; the entry's chamfer centres it onto
// the thread within this of the axis.
constexpr double kEntryLateralTolerance = 0.0015;  // m
// A screw that ran out on the bit is clear of its thread once lifted this far past the run-out.
constexpr double kRunOutClearance = 0.005;  // m
// Retention (push-in fittings): re-seat within these of the seated pose, after backing out by
// kRetentionRearm first.
constexpr double kRetentionLateralTolerance = 0.0005;
constexpr double kRetentionAxialTolerance = 0.001;
constexpr double kRetentionAngleTolerance = 0.0524;
constexpr double kRetentionRearm = 0.002;
// A latch that clicked holds against any pull for this long (s): the weld's own settling into
// the seat (its time constant is 4 ms).
constexpr double kRetentionSettle = 0.02;

}  // namespace

// Thread friction: the layout's, or a fault's for the components config.faults names.
void SimulatedRobot::Impl::apply_faults() {
  mjModel* m = model.get();
  for (std::size_t i = 0; i < components.size(); ++i) {
    if (!components[i].thread) continue;
    Thread& t = *components[i].thread;
    t.friction = layout.components[i].thread->friction_torque_nm;
    for (const auto& [name, torque] : config.faults.thread_friction_nm) {
      if (name == names[i]) t.friction = torque;
    }
    m->dof_frictionloss[t.rz_dof] = t.engaged ? t.friction : 0.0;
  }
}

// `c` is the screw on the mounted screwdriver's bit.
bool SimulatedRobot::Impl::on_bit(const Component& c) const noexcept {
  return mounted >= 0 && held >= 0 &&
         tools[static_cast<std::size_t>(mounted)].layout.type == ToolType::kScrewdriver &&
         &components[static_cast<std::size_t>(held)] == &c;
}

// A screw on the bit catches its thread unless the bit is loosening it or it has just run out
// and is still in the entry: the bit's push would press such a screw back into its first turn.
bool SimulatedRobot::Impl::kept_out_by_bit(const Component& c) const noexcept {
  if (!on_bit(c)) return false;
  const bool loosening = turning && turn_direction == robot::TurnDirection::kLoosen;
  return loosening || c.thread->ran_out;
}

void SimulatedRobot::Impl::update_threads() noexcept {
  mjModel* m = model.get();
  for (Component& c : components) {
    if (!c.thread) continue;
    Thread& t = *c.thread;
    const double tz = data->qpos[t.tz_qpos];
    const bool was_engaged = t.engaged;
    if (!on_bit(c) || tz >= t.length + kRunOutClearance) t.ran_out = false;
    // A screw on the bit rests on the entry, and its chamfer centres it; a free part must be
    // put on the axis.
    const double lateral = on_bit(c) ? kEntryLateralTolerance : kThreadLateralTolerance;
    if (t.engaged && tz >= t.length) {
      set_thread(t, false);  // run out of the thread: a free body from here on
      t.ran_out = on_bit(c);
    } else if (!t.engaged && !kept_out_by_bit(c) && tz >= 0.0 &&
               tz <= t.length - kThreadReengageFraction * t.pitch &&
               std::hypot(data->qpos[t.tx_qpos], data->qpos[t.ty_qpos]) < lateral &&
               std::abs(data->qpos[t.rx_qpos]) < kThreadAngleTolerance &&
               std::abs(data->qpos[t.ry_qpos]) < kThreadAngleTolerance) {
      // Back on its hole axis at the thread start: the thread catches where it is, and the
      // turn's seat stop moves to the turn at which this start reaches the seat.
      const double start = tz - t.c1 * data->qpos[t.rz_qpos];
      m->eq_data[mjNEQDATA * t.eq_thread] = start;
      const double span = m->jnt_range[2 * t.rz_joint + 1] - m->jnt_range[2 * t.rz_joint];
      m->jnt_range[2 * t.rz_joint] = -start / t.c1;
      m->jnt_range[2 * t.rz_joint + 1] = -start / t.c1 + span;
      t.catch_offset = {data->qpos[t.tx_qpos], data->qpos[t.ty_qpos], data->qpos[t.rx_qpos],
                        data->qpos[t.ry_qpos]};
      t.catch_rz = data->qpos[t.rz_qpos];
      set_thread(t, true);
    }
    if (t.engaged) {
      const double turned_in = std::abs(data->qpos[t.rz_qpos] - t.catch_rz);
      const double left = std::max(0.0, 1.0 - turned_in / (2.0 * std::numbers::pi));
      for (std::size_t k = 0; k < 4; ++k) {
        m->eq_data[mjNEQDATA * t.eq_locks[k]] = left * t.catch_offset[k];
      }
    }
    // A screw on the bit changes how the bit holds it when its thread lets go or catches.
    if (t.engaged != was_engaged && on_bit(c)) {
      couple_bit(tools[static_cast<std::size_t>(mounted)], static_cast<std::size_t>(held));
    }
  }
}

void SimulatedRobot::Impl::set_thread(Thread& t, bool engaged) noexcept {
  mjModel* m = model.get();
  t.engaged = engaged;
  m->eq_active[t.eq_thread] = engaged ? 1 : 0;
  for (const int eq : t.eq_locks) m->eq_active[eq] = engaged ? 1 : 0;
  m->jnt_limited[t.tz_joint] = engaged ? 1 : 0;
  m->jnt_limited[t.rz_joint] = engaged ? 1 : 0;
  m->dof_frictionloss[t.rz_dof] = engaged ? t.friction : 0.0;
}

void SimulatedRobot::Impl::update_retention() noexcept {
  for (Component& c : components) {
    if (c.eq_retain < 0) continue;
    const std::size_t index = static_cast<std::size_t>(&c - components.data());
    const ComponentLayout& info = layout.components[index];
    const Pose X_HC = relative_pose(c.retain_holder_body, c.body);
    const Vector3 a_H = c.X_HC_seated.linear() * info.retention_axis_C;
    if (c.retained) {
      // Axial part of the weld's translational constraint force (world frame rows).
      Vector3 f = Vector3::Zero();
      int row = 0;
      for (int r = 0; r < data->nefc && row < 3; ++r) {
        if (data->efc_type[r] == mjCNSTR_EQUALITY && data->efc_id[r] == c.eq_retain) {
          f[row++] = data->efc_force[r];
        }
      }
      // The weld pulls its second body (the plug) by -f: f along the plug's axis out of the port
      // is a pull on the plug, against the latch. A push in is borne by the plug's shoulder: a
      // latch the insertion pushed on 0.4 N past its 15 N let go 21 ms after it clicked. While
      // the weld draws the plug the last millimetre into its seat, its own pull is no load: it
      // read 19.6 N 1 ms after the click.
      const Vector3 a_W = body_pose(c.retain_holder_body).linear() * a_H;
      const bool settled = data->time - c.latched_at >= kRetentionSettle;
      if (settled && f.dot(a_W) > info.retention_force_n) {
        set_weld(c.eq_retain, false, nullptr);
        c.retained = false;
        c.retention_armed = false;
      }
    } else {
      const Vector3 d = X_HC.translation() - c.X_HC_seated.translation();
      const double axial = d.dot(a_H);
      if (axial > kRetentionRearm) c.retention_armed = true;
      const double lateral = (d - axial * a_H).norm();
      const double angle =
          Eigen::AngleAxisd(c.X_HC_seated.linear().transpose() * X_HC.linear()).angle();
      if (c.retention_armed && lateral < kRetentionLateralTolerance &&
          std::abs(axial) < kRetentionAxialTolerance && angle < kRetentionAngleTolerance) {
        set_weld(c.eq_retain, true, &c.X_HC_seated);  // clicks into its seat
        c.retained = true;
        c.latched_at = data->time;
      }
    }
  }
}

}  // namespace maintbot::sim
