// Fusion of observations whose poses contradict the prior's contacts: a screw seen tilted in its
// thread stays at its observed pose and the contacts that cannot hold are reported, never thrown.
#include "maintbot/perception/fusion.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "maintbot/perception/test/perception_test_support.hpp"

namespace maintbot::perception {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// screw_1 of the valve observed turned by `angle` about `axis` through its head.
Observation turned_screw(const model::Assembly& prior, double angle, const Vector3& axis) {
  const std::size_t screw = *prior.find_component("screw_1");
  const Pose X_WC = prior.X_WC(screw);
  const Vector3 p_head = X_WC * Vector3(0, 0, 0.027);
  Pose R = Pose::Identity();
  R.linear() = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
  Observation o;
  o.component = screw;
  o.name = "screw_1";
  o.status = ComponentStatus::kDisplaced;
  o.X_WC_prior = X_WC;
  o.X_WC = Eigen::Translation3d(p_head) * R * Eigen::Translation3d(-p_head) * X_WC;
  return o;
}

// Tilted by 3 degrees (the model's tolerance is 1): its thread, head and bore contacts cannot
// hold, each off by the tilt; the fused model is valid and has the screw where it was seen.
TEST(Fusion, ScrewTiltedInItsThreadIsKeptAtItsPoseAndItsContactsReportedBroken) {
  const model::Assembly prior = test::scenario("valve");
  const std::vector<Observation> obs{turned_screw(prior, 3.0 * kDeg, Vector3::UnitX())};
  FusedAssembly fused;
  ASSERT_NO_THROW(fused = fuse(prior, obs));
  ASSERT_EQ(fused.broken.size(), 3u);
  for (const BrokenContact& b : fused.broken) {
    EXPECT_EQ(prior.contact(b.contact).name, b.name);
    EXPECT_TRUE(b.component_a == obs[0].component || b.component_b == obs[0].component) << b.name;
    EXPECT_NEAR(b.angle_rad, 3.0 * kDeg, 1e-6) << b.name;
  }
  EXPECT_EQ(fused.data.contacts.size(), prior.contacts().size() - 3);
  std::unique_ptr<model::Assembly> model;
  ASSERT_NO_THROW(model = std::make_unique<model::Assembly>(fused.data));
  EXPECT_LT(translation_distance(model->X_WC(*fused.index_of[obs[0].component]), obs[0].X_WC),
            1e-12);
  EXPECT_LT(rotation_angle(model->X_WC(*fused.index_of[obs[0].component]), obs[0].X_WC), 1e-9);
}

// Within the tolerance (0.5 degrees of tilt), or turned about its own axis by any angle, nothing
// is contradicted.
TEST(Fusion, SmallTiltOrATurnAboutTheAxisBreaksNoContact) {
  const model::Assembly prior = test::scenario("valve");
  for (const Observation& o : {turned_screw(prior, 0.5 * kDeg, Vector3::UnitY()),
                               turned_screw(prior, 40.0 * kDeg, Vector3::UnitZ())}) {
    const std::vector<Observation> obs{o};
    const FusedAssembly fused = fuse(prior, obs);
    EXPECT_TRUE(fused.broken.empty());
    EXPECT_EQ(fused.data.contacts.size(), prior.contacts().size());
    EXPECT_NO_THROW(model::Assembly{fused.data});
  }
}

}  // namespace
}  // namespace maintbot::perception
