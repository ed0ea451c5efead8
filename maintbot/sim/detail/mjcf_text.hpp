// MJCF text writers shared by the cell's generators (cell.cpp, cell_tools.cpp). Sim-private.
#pragma once

#include <fmt/format.h>

#include <string>

#include "maintbot/core/pose.hpp"

namespace maintbot::sim {

inline std::string vec(const Vector3& v) {
  return fmt::format("{:.9g} {:.9g} {:.9g}", v.x(), v.y(), v.z());
}

// pos and quat attributes of a body, geom or site at X.
inline std::string pose_attributes(const Pose& X) {
  const Eigen::Quaterniond q(X.linear());
  return fmt::format(R"(pos="{}" quat="{:.12g} {:.12g} {:.12g} {:.12g}")", vec(X.translation()),
                     q.w(), q.x(), q.y(), q.z());
}

}  // namespace maintbot::sim
