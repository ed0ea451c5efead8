// Arm-versus-environment collision checks with FCL: the arm's link shapes (arm_geometry.hpp)
// against the occupied voxels of the perception map (fcl::OcTree over the octomap) and any known
// boxes. Unknown voxels are free here: next-best-view is what makes the work area known.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include "maintbot/motion/arm_geometry.hpp"
#include "maintbot/perception/voxel_map.hpp"
#include "maintbot/robot/kinematics.hpp"

namespace fcl {
template <typename S>
class CollisionObject;
}  // namespace fcl

namespace maintbot::motion {

class CollisionChecker {
 public:
  // `map` may be null (only boxes). The chain is referenced, not copied.
  CollisionChecker(const robot::SerialChain& chain, std::vector<LinkShape> shapes,
                   std::shared_ptr<const octomap::OcTree> map);
  ~CollisionChecker();
  CollisionChecker(const CollisionChecker&) = delete;
  CollisionChecker& operator=(const CollisionChecker&) = delete;

  // A known obstacle (a fixture, or ground truth in tests).
  void add_box(const Pose& X_WB, const Vector3& size);
  // Removes the known boxes (the map stays): for a world whose known objects move between
  // queries, so one checker (and the planner holding it) serves a whole run.
  void clear_boxes();
  // Shapes carried beyond the constructor's ones (a mounted tool, a held part); replaces the
  // previous set.
  void set_attached(std::vector<LinkShape> attached);

  [[nodiscard]] bool in_collision(const robot::VectorX& q) const;
  // Checks the straight joint-space segment every `step_rad` (max-norm); true if all free.
  [[nodiscard]] bool segment_free(const robot::VectorX& a, const robot::VectorX& b,
                                  double step_rad) const;

  [[nodiscard]] const robot::SerialChain& chain() const { return chain_; }
  [[nodiscard]] std::size_t checks() const { return checks_; }

 private:
  const robot::SerialChain& chain_;
  std::vector<LinkShape> shapes_;
  std::size_t own_shapes_ = 0;  // the constructor's; attached ones follow
  std::vector<std::unique_ptr<fcl::CollisionObject<double>>> links_;
  std::vector<std::unique_ptr<fcl::CollisionObject<double>>> environment_;
  std::size_t map_objects_ = 0;  // environment_ entries before the known boxes
  mutable std::vector<Pose> X_WL_;
  mutable std::size_t checks_ = 0;
};

}  // namespace maintbot::motion
