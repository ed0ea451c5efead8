// SimulatedRobot::Truth: the ground truth (ground_truth.hpp) read straight from the simulation's
// state, for the scorer, the fault injector and tests.
#include <algorithm>
#include <string>
#include <vector>

#include "maintbot/core/error.hpp"
#include "maintbot/sim/detail/simulated_robot_impl.hpp"

namespace maintbot::sim {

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

int SimulatedRobot::Truth::held_component() const noexcept { return s_.held; }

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

}  // namespace maintbot::sim
