// The simulated robot's sensors: the wrist F/T sensor (the mechanical load on the flange, the
// sensor's low-pass, then noise, bias and spike faults), the camera's point features at the camera
// rate (projection, occlusion, pixel noise and dropped frames) and RGB-D capture.
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>
#include <optional>

#include "maintbot/sim/detail/rgbd_renderer.hpp"
#include "maintbot/sim/detail/simulated_robot_impl.hpp"
#include "maintbot/sim/egl_context.hpp"

namespace maintbot::sim {

// What the tool side (flange, mounted tool and all it holds) applies on the sensor, in the
// sensor frame, about the sensor's point. MuJoCo's own force/torque sensors read through
// cfrc_int, which gets weld-constraint loads wrong (google-deepmind/mujoco#2533: a 20 N push
// on a welded tool read 1.6 N·m for 1.0 N·m, and a tool welded to a part that is itself held by
// a thread read couples of 10 N·m that no contact carries). So the reading is built here from
// what provably acts on the flange: the mount weld's constraint force (read where it acts on the
// tool's free joint, and taken with the opposite sign), the contacts on the flange itself, and
// the flange's weight.
Wrench SimulatedRobot::Impl::mechanical_load() noexcept {
  const mjModel* m = model.get();
  Vector3 f_W = Vector3::Zero();
  Vector3 tau_W = Vector3::Zero();
  const Pose X_WS = site_pose(ft_site);
  const Vector3& p_site = X_WS.translation();
  // The flange's weight at its centre of mass.
  const Vector3 p_com(data->xipos[3 * flange_body], data->xipos[3 * flange_body + 1],
                      data->xipos[3 * flange_body + 2]);
  const Vector3 weight(m->opt.gravity[0] * m->body_mass[flange_body],
                       m->opt.gravity[1] * m->body_mass[flange_body],
                       m->opt.gravity[2] * m->body_mass[flange_body]);
  f_W += weight;
  tau_W += (p_com - p_site).cross(weight);
  // Contacts on the flange's own geometry (the contact force acts on geom2's body; mjContact
  // frames have the normal along their first row).
  for (int i = 0; i < data->ncon; ++i) {
    const mjContact& c = data->contact[i];
    const int b1 = m->geom_bodyid[c.geom1], b2 = m->geom_bodyid[c.geom2];
    if (b1 != flange_body && b2 != flange_body) continue;
    mjtNum local[6];
    mj_contactForce(m, data.get(), i, local);
    Eigen::Matrix3d R_CW;
    for (int r = 0; r < 3; ++r) {
      for (int k = 0; k < 3; ++k) R_CW(r, k) = c.frame[3 * r + k];
    }
    Vector3 f = R_CW.transpose() * Vector3(local[0], local[1], local[2]);
    if (b1 == flange_body) f = -f;
    f_W += f;
    tau_W += (Vector3(c.pos[0], c.pos[1], c.pos[2]) - p_site).cross(f);
  }
  // The mount weld, if a tool is on: J^T f of its rows on the tool's free joint is the wrench
  // the weld applies on the tool, about the tool body's origin (linear dofs in the world frame,
  // angular ones in the body frame). The flange takes the opposite, on the same line of action:
  // exact, with no inversion of the arm's Jacobian (which fails near a wrist singularity). Only
  // the weld's rows and the tool's six columns are read.
  if (mounted >= 0) {
    const Tool& tool = tools[static_cast<std::size_t>(mounted)];
    const int dof = m->jnt_dofadr[m->body_jntadr[tool.body]];
    const bool sparse = mj_isSparse(m) != 0;
    Vector6 g = Vector6::Zero();
    for (int r = 0; r < data->nefc; ++r) {
      if (data->efc_type[r] != mjCNSTR_EQUALITY || data->efc_id[r] != tool.eq_mount) continue;
      const double f = data->efc_force[r];
      if (sparse) {
        const int begin = data->efc_J_rowadr[r];
        for (int k = begin; k < begin + data->efc_J_rownnz[r]; ++k) {
          const int col = data->efc_J_colind[k];
          if (col >= dof && col < dof + 6) g[col - dof] += data->efc_J[k] * f;
        }
      } else {
        for (int k = 0; k < 6; ++k) g[k] += data->efc_J[r * m->nv + dof + k] * f;
      }
    }
    const Pose X_WB = body_pose(tool.body);
    const Vector3 f_on_tool = g.head<3>();
    const Vector3 tau_on_tool = X_WB.linear() * g.tail<3>();
    f_W -= f_on_tool;
    tau_W -= tau_on_tool + (X_WB.translation() - p_site).cross(f_on_tool);
  }
  // The flange's loads are what the tool side applies on the sensor.
  Wrench F;
  F << X_WS.linear().transpose() * f_W, X_WS.linear().transpose() * tau_W;
  return F;
}

void SimulatedRobot::Impl::update_force_torque() noexcept {
  Wrench F = mechanical_load();
  // The sensor's low-pass on the mechanical load; the first sample starts it. Noise, bias and
  // spikes come after it, with their configured statistics.
  if (config.force_torque_cutoff_hz > 0.0 && wrench_filtered) {
    const double alpha =
        1.0 - std::exp(-2.0 * std::numbers::pi * config.force_torque_cutoff_hz * dt);
    F = filtered_wrench + alpha * (F - filtered_wrench);
  }
  filtered_wrench = F;
  wrench_filtered = true;
  const ForceTorqueFaults& f = config.faults.force_torque;
  if (f.force_noise_n > 0.0 || f.torque_noise_nm > 0.0) {
    for (int k = 0; k < 3; ++k) {
      F[k] += f.force_noise_n * unit_normal(rng);
      F[3 + k] += f.torque_noise_nm * unit_normal(rng);
    }
  }
  F += f.bias;
  if (f.spike_probability > 0.0 && unit_uniform(rng) < f.spike_probability) {
    F[static_cast<Eigen::Index>(rng() % 3)] +=
        (unit_uniform(rng) < 0.5 ? -1.0 : 1.0) * f.spike_force_n;
  }
  wrench = F;
}

void SimulatedRobot::Impl::update_camera() {
  if (step_count % camera_period_steps != 0) return;
  if (config.faults.camera.drop_probability > 0.0 &&
      unit_uniform(rng) < config.faults.camera.drop_probability) {
    return;
  }
  const mjModel* m = model.get();
  Pose X_WC = pose_of(data->cam_xpos + 3 * camera, data->cam_xmat + 9 * camera);
  X_WC.linear() =
      X_WC.linear() * Eigen::AngleAxisd(std::numbers::pi, Vector3::UnitX()).toRotationMatrix();
  const Pose X_CW = X_WC.inverse();
  const robot::CameraIntrinsics& K = layout.camera;
  frame.points.clear();
  for (std::size_t i = 0; i < components.size(); ++i) {
    const Pose X_WB = body_pose(components[i].body);
    const auto& markers = layout.components[i].markers_C;
    for (std::size_t k = 0; k < markers.size(); ++k) {
      const Vector3 p_WM = X_WB * markers[k];
      const Vector3 p_CM = X_CW * p_WM;
      if (p_CM.z() < 0.02) continue;
      Eigen::Vector2d uv = project(K, p_CM);
      if (!in_image(K, uv)) continue;
      // Occlusion: the first surface on the ray from the camera must be the marker's own.
      const Vector3 ray = p_WM - X_WC.translation();
      const double range = ray.norm();
      const Vector3 dir = ray / range;
      int geom = -1;
      const double hit = mj_ray(m, data.get(), X_WC.translation().data(), dir.data(), nullptr, 1,
                                wrist_body, &geom);
      const bool own = geom >= 0 && m->geom_bodyid[geom] == components[i].body;
      if (hit >= 0.0 && hit < range - (own ? 0.003 : 0.001)) continue;
      if (config.faults.camera.pixel_noise_px > 0.0) {
        uv.x() += config.faults.camera.pixel_noise_px * unit_normal(rng);
        uv.y() += config.faults.camera.pixel_noise_px * unit_normal(rng);
      }
      frame.points.push_back({static_cast<int>(i), static_cast<int>(k), uv, p_CM.z()});
    }
  }
  frame.time_s = data->time;
  frame.X_WC = X_WC;
  frame.sequence = ++frames_taken;
  have_frame = true;
}

double SimulatedRobot::render_wall_s() const noexcept { return impl_->render_wall_s; }

int SimulatedRobot::frames_rendered() const noexcept { return impl_->frames_rendered; }

std::optional<robot::RgbdImage> SimulatedRobot::capture_rgbd() {
  Impl& s = *impl_;
  if (s.renderer_failed) return std::nullopt;
  if (!s.renderer) {
    try {
      s.renderer = std::make_unique<RgbdRenderer>(s.model.get(), s.layout.camera);
    } catch (const RenderError& e) {
      spdlog::warn("RGB-D rendering unavailable: {}", e.what());
      s.renderer_failed = true;
      return std::nullopt;
    }
  }
  const auto start = std::chrono::steady_clock::now();
  robot::RgbdImage image = s.renderer->render(s.model.get(), s.data.get(), s.camera);
  s.render_wall_s +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ++s.frames_rendered;
  image.time_s = s.data->time;
  return image;
}

}  // namespace maintbot::sim
