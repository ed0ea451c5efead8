// What a replay of a trial needs from the simulation (issue 22): the cell's visual geometry per
// body, and every body's pose sampled at a fixed rate of simulated time; plain data, no MuJoCo
// types. The recorder (replay_recorder.hpp) fills it from the ground truth: a replay is for
// people watching a trial, like the trial's score, never for the run itself.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "maintbot/core/pose.hpp"

namespace maintbot::sim {

struct MjcfSource;  // mujoco_support.hpp

enum class GeomShape { kPlane, kSphere, kCapsule, kEllipsoid, kCylinder, kBox, kMesh };
[[nodiscard]] const char* to_string(GeomShape shape);

// One visual geom in its body's frame, with MuJoCo's size convention: box half-extents; sphere
// [r]; capsule and cylinder [r, half-length along z]; ellipsoid semi-axes; plane half-sizes.
struct RecordedGeom {
  GeomShape shape = GeomShape::kBox;
  std::array<double, 3> size{};
  Vector3 p_BG = Vector3::Zero();
  Eigen::Quaterniond q_BG = Eigen::Quaterniond::Identity();
  std::array<float, 4> rgba{0.5F, 0.5F, 0.5F, 1.0F};
  int mesh = -1;  // into Recording::meshes for kMesh
};

// A mesh's vertices (x y z, in the geom frame) and triangles (three vertex indices each).
struct RecordedMesh {
  std::vector<float> vertices;
  std::vector<int> triangles;
};

enum class BodyKind { kCell, kArm, kTool, kComponent };
[[nodiscard]] const char* to_string(BodyKind kind);

struct RecordedBody {
  std::string name;  // the component's, the tool's or the arm link's name
  BodyKind kind = BodyKind::kCell;
  std::vector<RecordedGeom> geoms;
};

// Body poses in the world, x y z qw qx qy qz.
using BodyPose = std::array<double, 7>;

struct Recording {
  double rate_hz = 30.0;
  std::vector<RecordedBody> bodies;
  std::vector<RecordedMesh> meshes;
  std::vector<double> t;        // s of simulated time, one per frame
  std::vector<BodyPose> poses;  // frame-major: poses[frame * bodies.size() + body]
  // The full position state per frame (MuJoCo qpos), so that a video can be rendered from the
  // recording by the simulator's own kinematics; not part of a replay file.
  std::vector<std::vector<double>> qpos;
  // The cell the recording was made in, to compile again for rendering (null: unknown).
  std::shared_ptr<const MjcfSource> cell;

  [[nodiscard]] std::size_t frames() const { return t.size(); }
  [[nodiscard]] const BodyPose& pose(std::size_t frame, std::size_t body) const {
    return poses[frame * bodies.size() + body];
  }
};

}  // namespace maintbot::sim
