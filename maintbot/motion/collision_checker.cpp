#include "maintbot/motion/collision_checker.hpp"

#include <fcl/geometry/octree/octree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>

#include <algorithm>
#include <cmath>

#include "maintbot/core/error.hpp"

namespace maintbot::motion {
namespace {

std::shared_ptr<fcl::CollisionGeometry<double>> geometry_of(const LinkShape& s) {
  switch (s.kind) {
    case ShapeKind::kCapsule:
      return std::make_shared<fcl::Capsule<double>>(s.radius, s.length);
    case ShapeKind::kCylinder:
      return std::make_shared<fcl::Cylinder<double>>(s.radius, s.length);
    case ShapeKind::kBox:
      break;
  }
  return std::make_shared<fcl::Box<double>>(s.box_size.x(), s.box_size.y(), s.box_size.z());
}

}  // namespace

CollisionChecker::CollisionChecker(const robot::SerialChain& chain, std::vector<LinkShape> shapes,
                                   std::shared_ptr<const octomap::OcTree> map)
    : chain_(chain) {
  set_attached(std::move(shapes));
  own_shapes_ = shapes_.size();
  if (map) {
    environment_.push_back(
        std::make_unique<fcl::CollisionObject<double>>(std::make_shared<fcl::OcTree<double>>(map)));
  }
  map_objects_ = environment_.size();
}

CollisionChecker::~CollisionChecker() = default;

void CollisionChecker::add_box(const Pose& X_WB, const Vector3& size) {
  auto object = std::make_unique<fcl::CollisionObject<double>>(
      std::make_shared<fcl::Box<double>>(size.x(), size.y(), size.z()));
  object->setTransform(X_WB);
  object->computeAABB();
  environment_.push_back(std::move(object));
}

void CollisionChecker::clear_boxes() { environment_.resize(map_objects_); }

void CollisionChecker::set_attached(std::vector<LinkShape> attached) {
  for (const LinkShape& s : attached) {
    if (s.link < 1 || s.link > chain_.dof()) {
      throw InputError({}, "link shape on link " + std::to_string(s.link) + " of a " +
                               std::to_string(chain_.dof()) + "-joint chain");
    }
  }
  shapes_.resize(own_shapes_);
  links_.resize(own_shapes_);
  for (LinkShape& s : attached) {
    links_.push_back(std::make_unique<fcl::CollisionObject<double>>(geometry_of(s)));
    shapes_.push_back(std::move(s));
  }
}

bool CollisionChecker::in_collision(const robot::VectorX& q) const {
  ++checks_;
  link_poses(chain_, q, X_WL_);
  const fcl::CollisionRequest<double> request;
  for (std::size_t i = 0; i < shapes_.size(); ++i) {
    fcl::CollisionObject<double>& link = *links_[i];
    link.setTransform(X_WL_[static_cast<std::size_t>(shapes_[i].link - 1)] * shapes_[i].X_LS);
    link.computeAABB();
    for (const auto& obstacle : environment_) {
      if (!link.getAABB().overlap(obstacle->getAABB())) continue;
      fcl::CollisionResult<double> result;
      if (fcl::collide(&link, obstacle.get(), request, result) > 0) return true;
    }
  }
  return false;
}

bool CollisionChecker::segment_free(const robot::VectorX& a, const robot::VectorX& b,
                                    double step_rad) const {
  const double span = (b - a).cwiseAbs().maxCoeff();
  const int n = std::max(1, static_cast<int>(std::ceil(span / step_rad)));
  for (int k = 0; k <= n; ++k) {
    if (in_collision(a + (b - a) * (static_cast<double>(k) / n))) return false;
  }
  return true;
}

}  // namespace maintbot::motion
