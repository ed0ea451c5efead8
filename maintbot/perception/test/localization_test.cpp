// Localization in rendered scenes: the valve block and the panel plate registered from a prior
// off by a few millimetres and degrees, a removed screw reported absent, a moved part displaced.
#include "maintbot/perception/localization.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>

#include "maintbot/perception/fusion.hpp"
#include "maintbot/perception/test/perception_test_support.hpp"

namespace maintbot::perception {
namespace {

constexpr double kDepthNoise = 0.001;  // m, sigma of the simulated depth sensor
constexpr double kDeg = std::numbers::pi / 180.0;

// Two oblique views from 0.3 m above the work piece, offset diagonally towards the robot so
// that the top and two side faces of a box are seen by each, three sides by the pair.
Scene render_scene(const model::Assembly& scene, const Vector3& p_WT, std::uint64_t seed) {
  test::SceneCamera camera(scene);
  std::vector<robot::RgbdImage> images;
  for (const Vector3& offset : {Vector3(-0.10, -0.12, 0.30), Vector3(-0.10, 0.12, 0.30)}) {
    EXPECT_TRUE(camera.move_camera(test::look_at(p_WT + offset, p_WT)));
    auto image = camera.capture(kDepthNoise, seed++);
    EXPECT_TRUE(image.has_value());
    if (image) images.push_back(std::move(*image));
  }
  return make_scene(std::move(images));
}

// The prior of `truth` with component `name` off by dp and a rotation of angle about axis.
model::Assembly perturbed(const model::Assembly& truth, const std::string& name, const Vector3& dp,
                          double angle, const Vector3& axis) {
  Pose X = Pose::Identity();
  X.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  X.translation() = dp;
  return test::moved(truth, name, X);
}

struct Error {
  double position_m;
  double angle_rad;
};

Error error_of(const Observation& obs, const model::Assembly& truth) {
  const Pose X_true = truth.X_WC(obs.component);
  return {translation_distance(obs.X_WC, X_true), rotation_angle(obs.X_WC, X_true)};
}

// The acceptance figures of issue 8: 2 mm and 1 degree.
constexpr double kMaxPositionError = 0.002;
constexpr double kMaxAngleError = 1.0 * kDeg;

TEST(Localization, ValveBlockWithinTwoMillimetresAndOneDegree) {
  const model::Assembly truth = test::scenario("valve");
  const std::size_t valve = *truth.find_component("valve");
  const Vector3 p_WT = truth.X_WC(valve).translation();
  const Scene scene = render_scene(truth, p_WT, 11);
  // The prior off by 3 mm and 2 degrees: the scenario's stated uncertainty.
  const model::Assembly prior =
      perturbed(truth, "valve", Vector3(0.003, -0.003, 0.002), 2.0 * kDeg, Vector3(0.2, 0.3, 1.0));
  const Localizer localizer;
  const std::vector<Observation> obs = localizer.localize(prior, scene);
  const Error prior_error{translation_distance(prior.X_WC(valve), truth.X_WC(valve)),
                          rotation_angle(prior.X_WC(valve), truth.X_WC(valve))};
  const Error e = error_of(obs[valve], truth);
  std::printf(
      "valve: prior error %.2f mm %.2f deg -> %.3f mm %.3f deg, rms %.2f mm, inliers %.2f\n",
      1e3 * prior_error.position_m, prior_error.angle_rad / kDeg, 1e3 * e.position_m,
      e.angle_rad / kDeg, 1e3 * obs[valve].rms_m, obs[valve].inlier_fraction);
  EXPECT_LT(e.position_m, kMaxPositionError);
  EXPECT_LT(e.angle_rad, kMaxAngleError);
  EXPECT_EQ(obs[valve].status, ComponentStatus::kPresent);
  // Point-to-plane residuals of a 1 mm depth noise seen obliquely: about 1 mm, not more than 2.
  EXPECT_LT(obs[valve].rms_m, 0.002);
  EXPECT_GT(obs[valve].inlier_fraction, 0.8);
  for (const Observation& o : obs) {
    std::printf("  %-10s %-10s rms %.2f mm inliers %.2f of %zu, err %.2f mm\n", o.name.c_str(),
                std::string(to_string(o.status)).c_str(), 1e3 * o.rms_m, o.inlier_fraction,
                o.expected_samples, 1e3 * error_of(o, truth).position_m);
  }
}

TEST(Localization, PanelPlateWithinTwoMillimetresAndOneDegree) {
  const model::Assembly truth = test::scenario("panel");
  const std::size_t plate = *truth.find_component("plate");
  const Vector3 p_WT = truth.X_WC(plate).translation();
  const Scene scene = render_scene(truth, p_WT, 21);
  const model::Assembly prior = perturbed(truth, "plate", Vector3(-0.003, 0.0025, -0.002),
                                          2.0 * kDeg, Vector3(-0.1, 0.2, 1.0));
  const Localizer localizer;
  const std::vector<Observation> obs = localizer.localize(prior, scene);
  const Error e = error_of(obs[plate], truth);
  std::printf("plate: %.3f mm %.3f deg, rms %.2f mm, inliers %.2f\n", 1e3 * e.position_m,
              e.angle_rad / kDeg, 1e3 * obs[plate].rms_m, obs[plate].inlier_fraction);
  EXPECT_LT(e.position_m, kMaxPositionError);
  EXPECT_LT(e.angle_rad, kMaxAngleError);
  EXPECT_EQ(obs[plate].status, ComponentStatus::kPresent);
}

// The panel's housing, a rail the plate covers but for 3 cm at each end: only those ends and
// the sides are its own to see. With the whole work piece off by its stated uncertainty (3 mm,
// 2 degrees) it must come out within 2 mm / 1 degree (the samples of its top under the plate
// matched the plate's top and lifted it by the plate's 6 mm: 6.0-6.3 mm in the run).
TEST(Localization, PanelHousingUnderItsPlateWithinTwoMillimetresAndOneDegree) {
  const model::Assembly truth = test::scenario("panel");
  const std::size_t housing = *truth.find_component("housing");
  const Scene scene = render_scene(truth, truth.X_WC(housing).translation(), 51);
  model::AssemblyData d = truth.data();
  Pose X_off = Pose::Identity();
  X_off.linear() = Eigen::AngleAxisd(2.0 * kDeg, Vector3::UnitZ()).toRotationMatrix();
  X_off.translation() = Vector3(0.002, -0.002, 0.0015);
  d.X_WA = d.X_WA * X_off;
  const model::Assembly prior(d);
  const std::vector<Observation> obs = Localizer().localize(prior, scene);
  const Error e = error_of(obs[housing], truth);
  const Vector3 dp = obs[housing].X_WC.translation() - truth.X_WC(housing).translation();
  std::printf("housing: %.3f mm (z %.3f mm) %.3f deg, inliers %.2f\n", 1e3 * e.position_m,
              1e3 * dp.z(), e.angle_rad / kDeg, obs[housing].inlier_fraction);
  EXPECT_NE(obs[housing].status, ComponentStatus::kAbsent);
  EXPECT_LT(e.position_m, kMaxPositionError);
  EXPECT_LT(e.angle_rad, kMaxAngleError);
}

// The valve's manifold, a 24 cm block, seen on its top and long sides only (the views of
// render_scene stand inside its length): nothing of it pins its length but the edges of its top
// and the table points beside its silhouette, and fitted alone it slid 9-15 mm along it in the
// Panda's surveys (3.6-3.8 mm here). The valve and the screws found in place on it share the work piece's
// offset and pin that direction. With the whole work piece off by its stated uncertainty, mostly
// along the block, over three offsets and noise seeds, the fused manifold must be nearer its true
// pose than the block fitted alone every time, and nearer by at least 1.5 times over the three
// (measured: 3.5, 1.2 and 1.2 mm against 3.8, 3.6 and 3.7 mm).
TEST(Localization, ABlockSeenOnlyAlongItsLengthTakesThatDirectionFromThePartsOnIt) {
  const model::Assembly truth = test::scenario("valve");
  const std::size_t manifold = *truth.find_component("manifold");
  const std::size_t valve = *truth.find_component("valve");
  const std::array<Vector3, 3> offsets{Vector3(0.003, 0.001, 0.0), Vector3(-0.003, -0.0015, 0.0),
                                       Vector3(0.0025, -0.002, 0.0)};
  double sum_fused = 0.0;
  double sum_alone = 0.0;
  for (std::size_t k = 0; k < offsets.size(); ++k) {
    const Scene scene = render_scene(truth, truth.X_WC(valve).translation(), 61 + 10 * k);
    model::AssemblyData d = truth.data();
    Pose X_off = Pose::Identity();
    X_off.linear() =
        Eigen::AngleAxisd((k % 2 == 0 ? 1.5 : -2.0) * kDeg, Vector3::UnitZ()).toRotationMatrix();
    X_off.translation() = offsets[k];
    d.X_WA = d.X_WA * X_off;
    const model::Assembly prior(d);
    const std::vector<Observation> obs = Localizer().localize(prior, scene);
    // The block alone: a prior without the parts on it (they stay in the scene).
    model::Assembly alone = prior;
    for (const char* part : {"hose", "screw_1", "screw_2", "valve"}) {
      alone = test::without(alone, part);
    }
    const std::vector<Observation> obs_alone = Localizer().localize(alone, scene);
    const Error e = error_of(obs[manifold], truth);
    const double e_alone = translation_distance(
        obs_alone[*alone.find_component("manifold")].X_WC, truth.X_WC(manifold));
    std::printf("offset %zu: manifold %.3f mm %.3f deg (alone %.3f mm), valve %.3f mm\n", k,
                1e3 * e.position_m, e.angle_rad / kDeg, 1e3 * e_alone,
                1e3 * error_of(obs[valve], truth).position_m);
    EXPECT_EQ(obs[manifold].status, ComponentStatus::kPresent);
    EXPECT_LT(e.position_m, e_alone);
    EXPECT_LT(e.angle_rad, 0.5 * kDeg);
    sum_fused += e.position_m;
    sum_alone += e_alone;
  }
  EXPECT_GT(sum_alone, 1.5 * sum_fused);
}

// A work piece a millimetre or three off its prior, as the survey finds it in the cell: every
// component must be found where it is, not left at its start. Inside the 3 mm depth tolerance
// the inlier fraction could not tell the fits from their starts, and the valve block stayed
// 1.6 mm off, the peg's block 2.3 mm, beyond the bit's and the peg's reach. Over two scenarios,
// three offsets each (along x, along y, skewed with a turn) and noise seeds: every removable
// part within 0.5 mm and a quarter of its prior's error; every base within half of it (these two
// views see the manifold's top and long sides only: 0.4-0.8 mm, against 0.02-0.06 mm in the
// cell's survey).
TEST(Localization, AWorkPieceAFewMillimetresOffIsFoundWhereItIs) {
  const std::array<Vector3, 3> offsets{Vector3(0.0016, 0.0, 0.0), Vector3(0.0, -0.0023, 0.0),
                                       Vector3(-0.0021, 0.0017, 0.0)};
  for (const char* name : {"valve", "peg_in_hole"}) {
    const model::Assembly truth = test::scenario(name);
    const Vector3 p_WT = truth.X_WC(0).translation();
    for (std::size_t k = 0; k < offsets.size(); ++k) {
      const Scene scene = render_scene(truth, p_WT, 71 + 10 * k);
      model::AssemblyData d = truth.data();
      Pose X_off = Pose::Identity();
      X_off.linear() =
          Eigen::AngleAxisd((k == 2 ? 0.5 : 0.0) * kDeg, Vector3::UnitZ()).toRotationMatrix();
      X_off.translation() = offsets[k];
      d.X_WA = d.X_WA * X_off;
      const model::Assembly prior(d);
      const std::vector<Observation> obs = Localizer().localize(prior, scene);
      for (const Observation& o : obs) {
        if (o.status == ComponentStatus::kUnobserved) continue;
        const double e = error_of(o, truth).position_m;
        const double e_prior = translation_distance(o.X_WC_prior, truth.X_WC(o.component));
        std::printf("%s offset %zu: %s %s %.3f mm (prior %.3f mm)\n", name, k, o.name.c_str(),
                    std::string(to_string(o.status)).c_str(), 1e3 * e, 1e3 * e_prior);
        EXPECT_EQ(o.status, ComponentStatus::kPresent) << name << " " << o.name;
        if (truth.component(o.component).is_base()) {
          EXPECT_LT(e, 0.5 * e_prior) << name << " " << o.name << " offset " << k;
          continue;
        }
        EXPECT_LT(e, 0.0005) << name << " " << o.name << " offset " << k;
        EXPECT_LT(e, 0.25 * e_prior) << name << " " << o.name << " offset " << k;
      }
    }
  }
}

TEST(Localization, RemovedScrewIsAbsentAndDroppedByFusion) {
  const model::Assembly prior = test::scenario("valve");
  const model::Assembly scene_model = test::without(prior, "screw_1");
  const std::size_t valve = *prior.find_component("valve");
  const Scene scene = render_scene(scene_model, prior.X_WC(valve).translation(), 31);
  const std::vector<Observation> obs = Localizer().localize(prior, scene);
  const std::size_t screw_1 = *prior.find_component("screw_1");
  const std::size_t screw_2 = *prior.find_component("screw_2");
  std::printf("screw_1 %s moved %.1f mm\n", std::string(to_string(obs[screw_1].status)).c_str(),
              1e3 * translation_distance(obs[screw_1].X_WC, obs[screw_1].X_WC_prior));
  std::printf("screw_1 inliers %.2f of %zu, screw_2 inliers %.2f of %zu\n",
              obs[screw_1].inlier_fraction, obs[screw_1].expected_samples,
              obs[screw_2].inlier_fraction, obs[screw_2].expected_samples);
  EXPECT_EQ(obs[screw_1].status, ComponentStatus::kAbsent);
  EXPECT_EQ(obs[screw_2].status, ComponentStatus::kPresent);
  EXPECT_EQ(obs[valve].status, ComponentStatus::kPresent);
  // Fusion drops the screw and its three contacts (thread, head, bore) and nothing else.
  const FusedAssembly fused = fuse(prior, obs);
  EXPECT_EQ(fused.data.components.size(), prior.components().size() - 1);
  EXPECT_EQ(fused.data.contacts.size(), prior.contacts().size() - 3);
  EXPECT_FALSE(fused.index_of[screw_1].has_value());
  const model::Assembly fused_model(fused.data);  // still a valid model
  EXPECT_FALSE(fused_model.find_component("screw_1").has_value());
  EXPECT_EQ(absent_components(obs), std::vector<std::size_t>{screw_1});
}

TEST(Localization, MovedPartIsDisplacedAndFusedAtItsObservedPose) {
  const model::Assembly prior = test::scenario("panel");
  const std::size_t plate = *prior.find_component("plate");
  // The plate pushed 12 mm along its length and turned 3 degrees: beyond the 8 mm / 4 degree
  // thresholds in translation, so it must come out displaced.
  Pose X = Pose::Identity();
  X.linear() = Eigen::AngleAxisd(3.0 * kDeg, Vector3::UnitZ()).toRotationMatrix();
  X.translation() = Vector3(0.012, 0.0, 0.0);
  const model::Assembly truth = test::moved(prior, "plate", X);
  const Scene scene = render_scene(truth, prior.X_WC(plate).translation(), 41);
  const std::vector<Observation> obs = Localizer().localize(prior, scene);
  const Error e = error_of(obs[plate], truth);
  std::printf("displaced plate: %.3f mm %.3f deg\n", 1e3 * e.position_m, e.angle_rad / kDeg);
  EXPECT_EQ(obs[plate].status, ComponentStatus::kDisplaced);
  EXPECT_LT(e.position_m, kMaxPositionError);
  EXPECT_LT(e.angle_rad, kMaxAngleError);
  const FusedAssembly fused = fuse(prior, obs);
  const model::Assembly fused_model(fused.data);
  EXPECT_LT(translation_distance(fused_model.X_WC(*fused.index_of[plate]), truth.X_WC(plate)),
            kMaxPositionError);
}

}  // namespace
}  // namespace maintbot::perception
