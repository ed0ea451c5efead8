// Perception in a trial (paper section IV-B, issue 8): the arm looks at the cell from a few
// camera poses chosen by next-best-view, moving there on planned paths through the robot
// interface; the depth frames build the voxel map of the cell, and the components are localized
// against their CAD prior by ICP (perception::Localizer). The observations feed the task planner
// (absent / displaced) and the interpreter's world state (perceived poses); the map feeds the
// path planner of the transfers.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "maintbot/model/assembly.hpp"
#include "maintbot/motion/arm_geometry.hpp"
#include "maintbot/perception/localization.hpp"
#include "maintbot/perception/next_best_view.hpp"
#include "maintbot/perception/voxel_map.hpp"
#include "maintbot/robot/kinematics.hpp"
#include "maintbot/robot/robot_interface.hpp"

namespace maintbot::experiments {

struct SurveyOptions {
  double depth_noise_m = 0.001;  // σ of the simulated depth sensor
  std::uint64_t seed = 1;
  perception::ViewPlanOptions views{perception::ViewStrategy::kNextBestView, 0.9, 6, 8};
  double joint_speed = 1.0;                    // rad/s, the slowest joint of a move between views
  std::vector<motion::LinkShape> link_shapes;  // the arm's, unpadded; empty: the LWA4p's
  perception::LocalizerOptions localizer;
  // false: the views and the map only (a resumed trial has its observations from the journal).
  bool localize = true;
};

// Where the survey looks: camera poses around the work piece, over the tool rack, over the
// corridor between them and over the storage places, and the work area whose voxels the views
// should make known.
struct SurveyPlan {
  std::vector<Pose> candidates_X_WC;
  // The first `localization_views` candidates are always taken, in order: the oblique pair on
  // the work piece that localization is measured with (docs/perception.md); next-best-view
  // chooses among the rest for the map.
  std::size_t localization_views = 0;
  perception::Aabb area;
};

[[nodiscard]] SurveyPlan plan_survey(const model::Assembly& prior);

struct SurveyResult {
  std::vector<perception::Observation> observations;  // one per prior component
  std::shared_ptr<perception::VoxelMap> map;
  std::vector<std::size_t> views;  // candidates taken, after the first frame from where it starts
  std::size_t frames = 0;          // depth frames inserted (views + the start frame)
  double coverage = 0.0;           // known fraction of the work area
  double motion_time_s = 0.0;      // robot time moving between views and back
  double compute_ms = 0.0;         // wall time of rendering, map, view choice and localization
  double localization_ms = 0.0;    // of which ICP and the fit tests
  std::string failure;             // non-empty: no frame could be taken
};

// Takes the start frame, covers the area, localizes, and brings the arm back to where it
// started. `chain` must be the robot's kinematics as a serial chain (for collision checks).
[[nodiscard]] SurveyResult survey(robot::RobotInterface& robot, const robot::SerialChain& chain,
                                  const model::Assembly& prior, const SurveyPlan& plan,
                                  const SurveyOptions& options);

}  // namespace maintbot::experiments
