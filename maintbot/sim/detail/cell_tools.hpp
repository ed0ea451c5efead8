// The tools of a generated cell (cell.cpp): each tool's body, fingers or bit, rack rails and mount
// weld, and the welds and couplings by which it holds the components. Sim-private.
#pragma once

#include <string>
#include <vector>

#include "maintbot/model/assembly.hpp"
#include "maintbot/sim/cell.hpp"

namespace maintbot::sim {

// Appends tool `tool`'s body to `world`, its mount weld to `equality`, its motors to `actuators`
// and its contact exclusions with the flange and the last arm link `wrist_body` to `contact`;
// fills `layout`.
void add_tool(std::string& world, std::string& equality, std::string& actuators,
              std::string& contact, const model::Tool& tool, ToolLayout& layout,
              const std::string& wrist_body);

// Appends the inactive grasp welds (gripper) or bit welds and spin couplings (screwdriver) of
// `tool` with each component that can be grasped or driven.
void add_tool_welds(std::string& equality, const model::Tool& tool,
                    const std::vector<ComponentLayout>& components);

}  // namespace maintbot::sim
