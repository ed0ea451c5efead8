#include "maintbot/sim/detail/replay_recorder.hpp"

#include <array>
#include <cmath>
#include <optional>
#include <string_view>
#include <utility>

namespace maintbot::sim {
namespace {

// MuJoCo's body names by the cell's contract (cell.hpp): c_<component>, tool_<tool> and the
// tool's own sub-bodies tool_<tool>_..., the world (id 0) holds the table and the fixed parts of
// the cell, everything else is the arm.
BodyKind kind_of(std::string_view name, int id) {
  if (id == 0) return BodyKind::kCell;
  if (name.rfind("c_", 0) == 0) return BodyKind::kComponent;
  if (name.rfind("tool_", 0) == 0) return BodyKind::kTool;
  return BodyKind::kArm;
}

std::string display_name(std::string_view name, BodyKind kind) {
  if (kind == BodyKind::kComponent) return std::string(name.substr(2));
  return std::string(name);
}

std::optional<GeomShape> shape_of(int type) {
  switch (type) {
    case mjGEOM_PLANE:
      return GeomShape::kPlane;
    case mjGEOM_SPHERE:
      return GeomShape::kSphere;
    case mjGEOM_CAPSULE:
      return GeomShape::kCapsule;
    case mjGEOM_ELLIPSOID:
      return GeomShape::kEllipsoid;
    case mjGEOM_CYLINDER:
      return GeomShape::kCylinder;
    case mjGEOM_BOX:
      return GeomShape::kBox;
    case mjGEOM_MESH:
      return GeomShape::kMesh;
    default:
      return std::nullopt;  // height fields are not drawn
  }
}

}  // namespace

// In the order of the enums (recording.hpp).
const char* to_string(GeomShape shape) {
  static constexpr std::array<const char*, 7> kNames{"plane",    "sphere", "capsule", "ellipsoid",
                                                     "cylinder", "box",    "mesh"};
  return kNames[static_cast<std::size_t>(shape)];
}

const char* to_string(BodyKind kind) {
  static constexpr std::array<const char*, 4> kNames{"cell", "arm", "tool", "component"};
  return kNames[static_cast<std::size_t>(kind)];
}

ReplayRecorder::ReplayRecorder(const mjModel* m, double rate_hz) {
  recording_.rate_hz = rate_hz;
  std::vector<int> mesh_index(static_cast<std::size_t>(m->nmesh), -1);
  for (int b = 0; b < m->nbody; ++b) {
    const char* raw = mj_id2name(m, mjOBJ_BODY, b);
    const std::string_view name = raw != nullptr ? raw : "";
    RecordedBody body;
    body.kind = kind_of(name, b);
    body.name = b == 0 ? "world" : display_name(name, body.kind);
    for (int g = m->body_geomadr[b]; g >= 0 && g < m->body_geomadr[b] + m->body_geomnum[b]; ++g) {
      const std::optional<GeomShape> shape = shape_of(m->geom_type[g]);
      if (!shape || m->geom_group[g] > 2 || m->geom_rgba[4 * g + 3] <= 0.0F) continue;
      RecordedGeom geom;
      geom.shape = *shape;
      for (int k = 0; k < 3; ++k) geom.size[static_cast<std::size_t>(k)] = m->geom_size[3 * g + k];
      geom.p_BG = Vector3(m->geom_pos[3 * g], m->geom_pos[3 * g + 1], m->geom_pos[3 * g + 2]);
      geom.q_BG = Eigen::Quaterniond(m->geom_quat[4 * g], m->geom_quat[4 * g + 1],
                                     m->geom_quat[4 * g + 2], m->geom_quat[4 * g + 3]);
      for (int k = 0; k < 4; ++k) geom.rgba[static_cast<std::size_t>(k)] = m->geom_rgba[4 * g + k];
      if (*shape == GeomShape::kMesh) {
        const int id = m->geom_dataid[g];
        if (id < 0) continue;
        auto& index = mesh_index[static_cast<std::size_t>(id)];
        if (index < 0) {
          RecordedMesh mesh;
          const int v0 = m->mesh_vertadr[id];
          const int nv = m->mesh_vertnum[id];
          mesh.vertices.assign(m->mesh_vert + 3 * v0, m->mesh_vert + 3 * (v0 + nv));
          const int f0 = m->mesh_faceadr[id];
          const int nf = m->mesh_facenum[id];
          mesh.triangles.assign(m->mesh_face + 3 * f0, m->mesh_face + 3 * (f0 + nf));
          index = static_cast<int>(recording_.meshes.size());
          recording_.meshes.push_back(std::move(mesh));
        }
        geom.mesh = index;
      }
      body.geoms.push_back(geom);
    }
    if (body.geoms.empty()) continue;
    recording_.bodies.push_back(std::move(body));
    body_ids_.push_back(b);
  }
}

void ReplayRecorder::sample(const mjModel* m, const mjData* d) {
  if (d->time + 1e-9 < next_t_) return;
  const double period = 1.0 / recording_.rate_hz;
  next_t_ = next_t_ < 0.0 ? d->time + period : next_t_ + period;
  if (next_t_ <= d->time) next_t_ = d->time + period;  // after a restore to a later time
  recording_.t.push_back(d->time);
  for (const int b : body_ids_) {
    recording_.poses.push_back({d->xpos[3 * b], d->xpos[3 * b + 1], d->xpos[3 * b + 2],
                                d->xquat[4 * b], d->xquat[4 * b + 1], d->xquat[4 * b + 2],
                                d->xquat[4 * b + 3]});
  }
  recording_.qpos.emplace_back(d->qpos, d->qpos + m->nq);
}

Recording ReplayRecorder::take() {
  // The frames move out (a trial's are megabytes); the geometry stays for the next frames.
  Recording out;
  out.rate_hz = recording_.rate_hz;
  out.bodies = recording_.bodies;
  out.meshes = recording_.meshes;
  out.t = std::exchange(recording_.t, {});
  out.poses = std::exchange(recording_.poses, {});
  out.qpos = std::exchange(recording_.qpos, {});
  next_t_ = -1.0;
  return out;
}

}  // namespace maintbot::sim
