// Re-localization in rendered scenes (issue 17): a peg dropped beside its block or back into its
// bore, found from where the gripper held it; a servo target found again from a belief a few
// millimetres off; without the search, a dropped part is not found where it was held. Several
// depth-noise seeds each. (A peg lying on its side is not tested: MuJoCo 2.2.2 collides a
// cylinder with the box table at one point, and a peg laid on it rolls away, docs/sim.md.)
#include "maintbot/perception/relocalization.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <optional>

#include "maintbot/perception/test/perception_test_support.hpp"

namespace maintbot::perception {
namespace {

constexpr double kDepthNoise = 0.001;  // m
constexpr double kDeg = std::numbers::pi / 180.0;

// The executor's look: the first two reachable views of views_around(target).
Scene look_at_target(test::SceneCamera& camera, const Vector3& target, std::uint64_t seed) {
  std::vector<robot::RgbdImage> images;
  for (const Pose& X_WC : views_around(target)) {
    if (images.size() == 2) break;
    if (!camera.move_camera(X_WC)) continue;
    auto image = camera.capture(kDepthNoise, seed++);
    if (image) images.push_back(std::move(*image));
  }
  EXPECT_EQ(images.size(), 2U);
  return make_scene(std::move(images));
}

Pose pose(const Vector3& xyz, const Vector3& rpy_deg) {
  Pose X = Pose::Identity();
  X.linear() = (Eigen::AngleAxisd(rpy_deg.z() * kDeg, Vector3::UnitZ()) *
                Eigen::AngleAxisd(rpy_deg.y() * kDeg, Vector3::UnitY()) *
                Eigen::AngleAxisd(rpy_deg.x() * kDeg, Vector3::UnitX()))
                   .toRotationMatrix();
  X.translation() = xyz;
  return X;
}

// A look for the peg_in_hole peg from where the gripper held it (60 mm above its bore, upright),
// in a world with the peg moved to X_AP (assembly frame) out of its bore, or left in it.
struct DroppedPeg {
  model::Assembly world;
  RelocalizationQuery query;
};

DroppedPeg dropped_peg(std::optional<Pose> X_AP, double search_radius) {
  const model::Assembly prior = test::scenario("peg_in_hole");
  const std::size_t peg = *prior.find_component("peg");
  const std::size_t block = *prior.find_component("block");
  model::AssemblyData d = prior.data();
  if (X_AP) {
    d.components[peg].X_AC = *X_AP;
    d.contacts.clear();  // out of its bore (the block stays solid: the bore is not looked at)
  }
  DroppedPeg out{model::Assembly(d), {}};
  out.query.component = peg;
  out.query.name = "peg";
  out.query.shape = prior.component(peg).shape;
  out.query.X_WC_belief = translated(prior.X_WC(peg), Vector3(0, 0, 0.06));
  out.query.known = {{prior.component(block).shape, prior.X_WC(block)}};
  out.query.search_radius = search_radius;
  return out;
}

// Where the look aims for a dropped part: under the belief, just above the table.
Vector3 search_target(const RelocalizationQuery& q) {
  const Vector3 p = q.X_WC_belief.translation();
  return {p.x(), p.y(), q.table_z + 0.03};
}

void expect_found(const Observation& obs, const Pose& X_true, const char* what) {
  const double position = translation_distance(obs.X_WC, X_true);
  const double axis = std::acos(std::clamp(
      std::abs(obs.X_WC.linear().col(2).dot(X_true.linear().col(2))), -1.0, 1.0));
  std::printf("%s: %s at %.2f mm, axis %.2f deg, %.0f %% inliers\n", what,
              std::string(to_string(obs.status)).c_str(), 1e3 * position, axis / kDeg,
              100.0 * obs.inlier_fraction);
  EXPECT_EQ(obs.status, ComponentStatus::kDisplaced) << what;
  EXPECT_LT(position, 0.002) << what;
  EXPECT_LT(axis, 2.0 * kDeg) << what;
}

// The look's frames of the world, and what relocalize() finds in them against the truth.
void expect_peg_found(const DroppedPeg& case_, std::uint64_t seed, const char* what) {
  test::SceneCamera camera(case_.world);
  const Scene scene = look_at_target(camera, search_target(case_.query), 10 * seed);
  const sim::GroundTruth& truth = camera.robot().truth();
  const Pose X_true = truth.component_pose(truth.component_index("peg"));
  expect_found(relocalize(Localizer(), case_.query, scene), X_true, what);
}

TEST(Relocalization, APegStandingOnTheTableBesideTheBlockIsFound) {
  for (const std::uint64_t seed : {4U, 5U, 6U}) {
    expect_peg_found(dropped_peg(pose({0.08, 0.06, 0.0401}, {0, 0, 0}), 0.15), seed,
                     "standing peg");
  }
}

TEST(Relocalization, APegThatSlippedBackIntoItsBoreIsFoundThere) {
  for (const std::uint64_t seed : {7U, 8U, 9U}) {
    expect_peg_found(dropped_peg(std::nullopt, 0.15), seed, "peg in its bore");
  }
}

TEST(Relocalization, WithoutTheSearchADroppedPegIsNotFoundWhereItWasHeld) {
  const DroppedPeg case_ = dropped_peg(pose({0.08, 0.06, 0.0401}, {0, 0, 0}), 0.0);
  test::SceneCamera camera(case_.world);
  const Scene scene = look_at_target(camera, search_target(case_.query), 7);
  const Observation obs = relocalize(Localizer(), case_.query, scene);
  EXPECT_TRUE(obs.status == ComponentStatus::kAbsent ||
              obs.status == ComponentStatus::kUnobserved)
      << to_string(obs.status);
  EXPECT_TRUE(obs.X_WC.isApprox(case_.query.X_WC_belief));
}

TEST(Relocalization, AServoTargetIsFoundAgainFromABeliefAFewMillimetresOff) {
  const model::Assembly truth = test::scenario("valve");
  const std::size_t valve = *truth.find_component("valve");
  for (const std::uint64_t seed : {1U, 2U, 3U}) {
    RelocalizationQuery query;
    query.component = valve;
    query.name = "valve";
    query.shape = truth.component(valve).shape;
    const double a = 2.0 * std::numbers::pi * static_cast<double>(seed) / 3.0;
    Pose off = Pose::Identity();
    off.linear() = Eigen::AngleAxisd(1.5 * kDeg, Vector3::UnitZ()).toRotationMatrix();
    query.X_WC_belief = translated(truth.X_WC(valve), Vector3(0.003 * std::cos(a),
                                                              0.003 * std::sin(a), 0.0)) *
                        off;
    for (std::size_t i = 0; i < truth.components().size(); ++i) {
      if (i != valve) query.known.push_back({truth.component(i).shape, truth.X_WC(i)});
    }
    test::SceneCamera camera(truth);
    const Scene scene = look_at_target(camera, query.X_WC_belief.translation(), 10 * seed);
    const Observation obs = relocalize(Localizer(), query, scene);
    const double position = translation_distance(obs.X_WC, truth.X_WC(valve));
    const double angle = rotation_angle(obs.X_WC, truth.X_WC(valve));
    std::printf("valve from 3 mm / 1.5 deg off: %s at %.2f mm, %.2f deg\n",
                std::string(to_string(obs.status)).c_str(), 1e3 * position, angle / kDeg);
    EXPECT_EQ(obs.status, ComponentStatus::kPresent);
    EXPECT_LT(position, 0.002);
    EXPECT_LT(angle, 1.0 * kDeg);
  }
}

}  // namespace
}  // namespace maintbot::perception
