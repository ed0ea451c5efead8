#include "maintbot/sim/arm_kinematics.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <optional>
#include <vector>

#include "maintbot/core/data_dir.hpp"
#include "maintbot/core/error.hpp"
#include "maintbot/robot/inverse_kinematics.hpp"
#include "maintbot/robot/urdf_reader.hpp"
#include "maintbot/sim/detail/arm_chain.hpp"
#include "maintbot/sim/urdf_arm.hpp"

namespace maintbot::sim {
namespace {

namespace fs = std::filesystem;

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

bool is_urdf(const fs::path& path) { return path.extension() == ".urdf"; }

// The numeric `name` of `m` as N values; empty when the model has none.
robot::VectorX numeric(const mjModel* m, const char* name, Eigen::Index n) {
  const int id = mj_name2id(m, mjOBJ_NUMERIC, name);
  if (id < 0) return {};
  if (m->numeric_size[id] != n) {
    throw InputError({}, fmt::format("numeric '{}' needs {} values, one per arm joint", name, n),
                     name);
  }
  return Eigen::Map<const robot::VectorX>(m->numeric_data + m->numeric_adr[id], n);
}

ModelPtr compile_arm(const std::string& arm_path) {
  const std::string name = "arm.xml";
  return compile_mjcf(MjcfSource{name, {{name, arm_mjcf_text(arm_path)}}}, arm_path);
}

}  // namespace

Pose flange_home_W() {
  Pose X_WF = Pose::Identity();
  X_WF.linear() = Vector3(-1.0, 1.0, -1.0).asDiagonal();
  X_WF.translation() = Vector3(0.45, 0.0, 0.355);
  return X_WF;
}

robot::IkStep home_ik_step() {
  robot::IkStep step;
  step.max_iterations = 1000;
  step.max_step_rad = 0.2;
  return step;
}

int arm_dof(const mjModel* m) {
  int n = 0;
  while (mj_name2id(m, mjOBJ_JOINT, fmt::format("j{}", n + 1).c_str()) >= 0) ++n;
  if (n < 6 || n > robot::SerialChain::kMaxDof) {
    throw InputError({},
                     fmt::format("an arm needs joints j1..jN with N = 6..{}, found {}",
                                 robot::SerialChain::kMaxDof, n),
                     "j1");
  }
  return n;
}

robot::SerialChain arm_chain_from_model(const mjModel* m) {
  DataPtr d(mj_makeData(m));
  mj_kinematics(m, d.get());
  mj_comPos(m, d.get());
  mj_camlight(m, d.get());  // camera poses are not part of mj_kinematics

  const Eigen::Index n = arm_dof(m);
  const robot::VectorX velocity = numeric(m, kVelocityLimits, n);
  if (velocity.size() != n || !(velocity.array() > 0.0).all()) {
    throw InputError(
        {},
        fmt::format("the arm needs <custom><numeric name=\"{}\" data=\"...\"/> with {} "
                    "positive joint velocity limits (rad/s)",
                    kVelocityLimits, n),
        kVelocityLimits);
  }
  std::vector<robot::ChainJoint> joints;
  robot::JointLimits limits{robot::VectorX(n), robot::VectorX(n), velocity, robot::VectorX(n)};
  Pose X_WB = Pose::Identity();
  Pose X_WP = Pose::Identity();
  int last_body = -1;
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::string name = fmt::format("j{}", i + 1);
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
    const int a = require_id(m, mjOBJ_ACTUATOR, fmt::format("a{}", i + 1));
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
  X_LC.linear() =
      X_LC.linear() * Eigen::AngleAxisd(std::numbers::pi, Vector3::UnitX()).toRotationMatrix();
  return robot::SerialChain(X_WB, std::move(joints), std::move(limits), X_LF, X_LC, X_LS);
}

std::string resolve_arm_file(const std::string& robot) {
  const fs::path path(robot);
  std::vector<fs::path> folders;
  if (is_urdf(path) || path.extension() == ".xml") {
    if (!fs::is_regular_file(path)) throw InputError({robot}, "no such robot file");
    return robot;
  }
  if (fs::is_directory(path)) folders.push_back(path);
  if (path.filename() == path) folders.push_back(data_dir() / "robots" / path);
  if (path.has_parent_path() && path.parent_path().filename() == "robots") {
    folders.push_back(data_dir() / "robots" / path.filename());
  }
  std::string tried;
  for (const fs::path& folder : folders) {
    const std::string name = fs::path(folder).filename().string();
    for (const char* ext : {".xml", ".urdf"}) {
      const fs::path file = folder / (name + ext);
      if (fs::is_regular_file(file)) return file.string();
      tried += (tried.empty() ? "" : ", ") + file.string();
    }
  }
  throw InputError({robot},
                   "not a robot: give robots/NAME (holding NAME.xml or NAME.urdf), a .urdf or an "
                   ".xml file" +
                       (tried.empty() ? std::string() : " (looked for " + tried + ")"));
}

std::string arm_mjcf_text(const std::string& arm_path) {
  if (is_urdf(arm_path)) return arm_mjcf_from_description(robot::read_urdf_file(arm_path));
  return read_text_file(arm_path);
}

robot::SerialChain load_arm_kinematics(const std::string& arm_path) {
  const ModelPtr m = compile_arm(arm_path);
  return arm_chain_from_model(m.get());
}

namespace {

// The collision shapes of a compiled arm model, on the links they move with.
std::vector<motion::LinkShape> link_shapes_of(const mjModel* m) {
  DataPtr d(mj_makeData(m));
  mj_kinematics(m, d.get());
  const int n = arm_dof(m);
  // The arm link (1..N) each body moves with: its own joint's, or its nearest jointed parent's.
  std::vector<int> link_of(static_cast<std::size_t>(m->nbody), 0);
  for (int k = 1; k <= n; ++k) {
    const int j = require_id(m, mjOBJ_JOINT, fmt::format("j{}", k));
    link_of[static_cast<std::size_t>(m->jnt_bodyid[j])] = k;
  }
  for (int b = 1; b < m->nbody; ++b) {
    const auto i = static_cast<std::size_t>(b);
    if (link_of[i] == 0 && m->body_jntnum[b] == 0) {
      link_of[i] = link_of[static_cast<std::size_t>(m->body_parentid[b])];
    }
  }
  std::vector<motion::LinkShape> shapes;
  for (int g = 0; g < m->ngeom; ++g) {
    const int body = m->geom_bodyid[g];
    const int link = link_of[static_cast<std::size_t>(body)];
    if (link == 0 || (m->geom_contype[g] == 0 && m->geom_conaffinity[g] == 0)) continue;
    int link_body = body;
    while (m->body_jntnum[link_body] == 0) link_body = m->body_parentid[link_body];
    motion::LinkShape s;
    s.link = link;
    s.X_LS = body_pose_W(d.get(), link_body).inverse() *
             pose_of(d->geom_xpos + 3 * g, d->geom_xmat + 9 * g);
    const double* size = m->geom_size + 3 * g;
    switch (m->geom_type[g]) {
      case mjGEOM_CAPSULE:
        s.kind = motion::ShapeKind::kCapsule;
        s.radius = size[0];
        s.length = 2.0 * size[1];
        break;
      case mjGEOM_SPHERE:
        s.kind = motion::ShapeKind::kCapsule;
        s.radius = size[0];
        break;
      case mjGEOM_CYLINDER:
        s.kind = motion::ShapeKind::kCylinder;
        s.radius = size[0];
        s.length = 2.0 * size[1];
        break;
      case mjGEOM_BOX:
        s.kind = motion::ShapeKind::kBox;
        s.box_size = 2.0 * Vector3(size[0], size[1], size[2]);
        break;
      default:
        continue;
    }
    shapes.push_back(s);
  }
  return shapes;
}

}  // namespace

std::vector<motion::LinkShape> arm_link_shapes(const std::string& arm_path) {
  return link_shapes_of(compile_arm(arm_path).get());
}

std::string default_arm_mjcf_path() { return default_arm_file().string(); }

robot::VectorX home_configuration(const std::string& arm_path) {
  const ModelPtr m = compile_arm(arm_path);
  const robot::SerialChain chain = arm_chain_from_model(m.get());
  const robot::JointLimits& limits = chain.limits();
  const Pose& X_LF = chain.frame_on_last_link(robot::ArmFrame::kFlange);
  const auto solve = [&](const robot::VectorX& seed) {
    return robot::solve_pose_ik(chain, X_LF, flange_home_W(), seed, kHomeTolerance,
                                home_ik_step());
  };
  robot::VectorX seed = numeric(m.get(), kHomeSeed, chain.dof());
  if (seed.size() != 0) {  // the file's own seed (the LWA4p's old constant home)
    const robot::IkResult home = solve(seed);
    if (home.converged) return home.q;
  } else {
    // From the middle of the ranges, unless that solution takes a link down to the table (the
    // UR5's, all of whose ranges are centred on its stretched pose, reached over with its upper
    // arm on the table, and every transfer from there started in collision): then from seeds
    // with the second and third joints turned (a UR-type arm's shoulder and elbow), the solution
    // whose links stay highest.
    const std::vector<motion::LinkShape> shapes = link_shapes_of(m.get());
    const auto clearance = [&](const robot::VectorX& q) {
      return motion::lowest_link_clearance(chain, shapes, q);
    };
    const robot::VectorX mid = 0.5 * (limits.lower + limits.upper);
    std::optional<robot::VectorX> best;
    double best_clearance = -std::numeric_limits<double>::infinity();
    const robot::IkResult from_mid = solve(mid);
    if (from_mid.converged) {
      best_clearance = clearance(from_mid.q);
      best = from_mid.q;
    }
    constexpr double kTableClearance = 0.05;  // m between the table and the lowest link
    constexpr double kQuarter = 0.5 * std::numbers::pi;
    if (best_clearance < kTableClearance && chain.dof() >= 3) {
      for (const double shoulder : {-kQuarter, -0.5 * kQuarter, 0.5 * kQuarter, kQuarter}) {
        for (const double elbow : {-kQuarter, 0.0, kQuarter}) {
          robot::VectorX s = mid;
          s[1] += shoulder;
          s[2] += elbow;
          s = s.cwiseMax(limits.lower).cwiseMin(limits.upper);
          const robot::IkResult home = solve(s);
          if (!home.converged) continue;
          const double c = clearance(home.q);
          if (c > best_clearance + 1e-6) {
            best_clearance = c;
            best = home.q;
          }
        }
      }
    }
    if (best) return *best;
  }
  throw InputError({arm_path},
                   "the arm cannot point its flange straight down at (0.45, 0, 0.355) m (the home "
                   "configuration's IK did not converge from its home seed)");
}

}  // namespace maintbot::sim
