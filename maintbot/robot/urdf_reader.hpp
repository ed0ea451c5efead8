// Reads a serial arm from a URDF file with urdfdom (Debian's liburdfdom). The tree is checked
// first with TinyXML (the parser urdfdom uses) so every error names the file, the line and the
// element: a joint naming a missing link, a link with two parents, a loop of links, a moving joint
// without limits, an unexpanded xacro file, a mesh that cannot be found. urdfdom then builds the
// model; its own complaints (logged through console_bridge) become the error text.
#pragma once

#include <string>

#include "maintbot/robot/robot_description.hpp"

namespace maintbot::robot {

struct UrdfOptions {
  // The chain ends at this link (the flange). Empty: "flange", else "tool0", else the leaf with
  // the most moving joints above it.
  std::string tip_link;
  int min_dof = 6;  // an arm for maintbot has six or seven axes
};

// Throws InputError (file:line, the element) for anything the arm cannot be built from.
[[nodiscard]] RobotDescription read_urdf_file(const std::string& path,
                                              const UrdfOptions& options = {});

// `text` is a URDF document; `file` names it in messages and is the directory that relative and
// package:// mesh paths are resolved against (empty: the current directory).
[[nodiscard]] RobotDescription read_urdf_string(const std::string& text, const std::string& file,
                                                const UrdfOptions& options = {});

}  // namespace maintbot::robot
