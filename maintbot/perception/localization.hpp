// Localization of components against their CAD prior (paper sections I and IV-B: deviations
// between prior plan information and reality). Each component's shape surface is sampled, and the
// samples are registered to the observed cloud by point-to-plane ICP with nanoflann k-d trees,
// starting from the prior pose, or from where the registration of a larger removable neighbour it
// touches has moved it (a screw moves with the block it holds):
//  - model to data: samples facing a camera find their nearest observed point,
//  - data to model: observed points near the component find their nearest sample (this is what
//    pins a thin plate laterally: points beyond its edge pull on the edge),
// both with the residual n·(X p - q) on the model normal n, correspondences gated by distance (a
// coarse-to-fine schedule) and by the observed normal. Components are registered largest first,
// and observed points a registered surface explains are withheld from the smaller ones, so a
// screw head is not fitted to the block top it sits on.
//
// A base's pose is then fused with the fits of the parts found in place on it (they share the
// work piece's offset; refine_bases below).
//
// Fit quality is the depth-image test of the expected surface: a visible model sample is an
// inlier when the measured depth at its pixel agrees within a tolerance; a sample behind a nearer
// measured surface is occluded and does not count; one whose pixel sees farther (or nothing) is
// evidence that the surface is not there. Too few inliers: absent.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "maintbot/core/pose.hpp"
#include "maintbot/model/assembly.hpp"
#include "maintbot/perception/point_cloud.hpp"
#include "maintbot/perception/shape_surface.hpp"
#include "maintbot/robot/robot_interface.hpp"

namespace maintbot::perception {

enum class ComponentStatus {
  kPresent,     // where the prior says, within the displacement thresholds
  kDisplaced,   // found, away from the prior
  kAbsent,      // its expected surface is not observed
  kUnobserved,  // no camera saw where it should be: the prior stands
};

[[nodiscard]] std::string_view to_string(ComponentStatus status);

struct Observation {
  std::size_t component = 0;  // index into the prior Assembly
  std::string name;
  ComponentStatus status = ComponentStatus::kUnobserved;
  Pose X_WC = Pose::Identity();        // registered pose (the prior for absent / unobserved)
  Pose X_WC_prior = Pose::Identity();  // what the model said
  double rms_m = 0.0;                  // point-to-plane residual over the final correspondences
  double inlier_fraction = 0.0;        // of the expected (visible, unoccluded) surface samples
  std::size_t expected_samples = 0;
  std::size_t correspondences = 0;
  int iterations = 0;
};

// How well the depth images agree with a shape's expected surface at a pose.
struct DepthAgreement {
  static constexpr float kNotExpected = -1.0F;
  std::size_t expected = 0;      // visible, unoccluded samples
  double inlier_fraction = 0.0;  // of them, measured within the depth tolerance
  // Per image and sample (image-major): the truncated quadratic (MSAC) residual
  // min(|depth error|, tolerance)^2 / tolerance^2 (1 where the pixel sees nothing), or
  // kNotExpected (facing away, outside the image, occluded, explained by a neighbour).
  std::vector<float> residuals;
};

// A fit against the pose it started from: the depth test at both (none at a fit that moved
// beyond crop_margin: it slid onto something else), and whether the fit replaces the start.
struct FitJudgement {
  DepthAgreement at_start;
  DepthAgreement at_fit;
  bool take_fit = false;
};

struct LocalizerOptions {
  double sample_spacing = 0.002;                                  // m between surface samples ...
  std::size_t max_samples = 6000;                                 // ... coarsened for large shapes
  std::vector<double> gate_schedule{0.012, 0.006, 0.004, 0.003};  // m, correspondence gates
  int iterations_per_stage = 15;
  double normal_agreement = 0.7;       // cos of the largest model/observed normal angle
  double depth_tolerance = 0.003;      // m: 3 sigma of a 1 mm depth noise
  double explained_distance = 0.0025;  // m: observed points this close to a fit are its own
  // m beyond the shape's bounding sphere at the prior: the search range for a displaced
  // component, and the largest move a fit may make before it counts as having slid onto
  // something else.
  double crop_margin = 0.02;
  double absent_below = 0.4;          // inlier fraction under which a component is absent
  // A component registered after a larger neighbour it touches starts at the pose that
  // neighbour's registration implies; its own fit replaces that start only when it raises the
  // inlier fraction by this much.
  double seeded_fit_gain = 0.1;
  // A fit replaces its start unless its summed truncated residual is this fraction higher (ties
  // go to the fit: ICP weighs the cloud both ways, the depth test only along the view rays), or
  // its inlier fraction this much lower: it slid onto something else (fit_agrees_better).
  double fit_tie_residual = 0.02;
  double fit_inlier_loss = 0.1;
  std::size_t min_expected = 8;       // fewer expected samples: unobserved
  double displaced_distance = 0.008;  // m; the model's uncertainty is 3 mm per axis
  // m a fit may sink a component into a registered neighbour it rests on (planar contact); a
  // deeper fit is refused (it slid onto that neighbour's surface).
  double max_sink = 0.001;
  // rad a fit may tilt a component's axis off a registered neighbour's it sits in (screwed or
  // concentric contact); a larger tilt is refused (a pose the thread or bore cannot hold). A
  // component standing on the table that a fit tilts further is fitted again in the table's
  // plane (x, y and the turn about z).
  double max_axis_tilt = 0.07;
  double displaced_angle = 0.07;      // rad (4 degrees); the model's is 2 degrees
  DepthToCloudOptions cloud;
};

// One ICP result (exposed for tests and benchmarks).
struct ShapeFit {
  Pose X_WC = Pose::Identity();
  double rms_m = 0.0;
  std::size_t correspondences = 0;
  int iterations = 0;
  // Sum of J J^T over the final correspondences, J = [n; p x n] (W's origin): how well the
  // observations pin each direction of a small motion [t; w] of the shape (per unit residual
  // variance). A box seen on its top and one side pins the other side's direction weakly.
  Matrix6 information = Matrix6::Zero();
};

// A registered shape, whose surface explains the observed points on it.
struct PlacedShape {
  model::Shape shape;
  Pose X_WC = Pose::Identity();
};

// The observed points (all frames merged) with their camera origins.
struct Scene {
  std::vector<robot::RgbdImage> images;
  std::vector<Vector3> points_W;
  std::vector<Vector3> normals_W;
  std::vector<Vector3> origins_W;  // one per image
};

[[nodiscard]] Scene make_scene(std::vector<robot::RgbdImage> images,
                               const DepthToCloudOptions& options = {});

class Localizer {
 public:
  explicit Localizer(LocalizerOptions options = {});

  [[nodiscard]] const LocalizerOptions& options() const { return options_; }

  // Every component of `prior`, in the prior's order.
  [[nodiscard]] std::vector<Observation> localize(const model::Assembly& prior,
                                                  const Scene& scene) const;

  // ICP of one shape from X_WC_initial against `target_W` (points and normals, zero normal =
  // unknown), the samples' visibility judged from `origins_W`. `planar`: the shape moves only
  // in the world's xy plane and turns only about z (it stands on the table).
  [[nodiscard]] ShapeFit register_shape(const SurfaceSamples& samples, const Pose& X_WC_initial,
                                        std::span<const Vector3> target_W,
                                        std::span<const Vector3> target_normals_W,
                                        std::span<const Vector3> origins_W,
                                        bool planar = false) const;

  // Depth-image test of the expected surface at X_WC. Samples within explained_distance of an
  // `explained` surface (a face in contact with a registered neighbour) cannot tell the component
  // from that neighbour and are not expected.
  [[nodiscard]] DepthAgreement agreement(const SurfaceSamples& samples, const Pose& X_WC,
                                         std::span<const robot::RgbdImage> images,
                                         std::span<const PlacedShape> explained) const;

  // Whether a fit agrees with the images at least as well as the pose it started from.
  //  - With `gain` > 0 it must raise the inlier fraction by that much: a start seeded by a
  //    neighbour is a good guess that a screw head's few points may drag off at no cost.
  //  - Otherwise its truncated residuals, summed over the samples either pose expects (a sample
  //    one pose does not expect costing it in full), must be no higher, within the ties above.
  //    Inside the 3 mm depth tolerance the inlier fraction cannot tell poses a millimetre or two
  //    apart, and it is lenient to a pose sunk into the true surface, whose samples the real
  //    surface in front of them hides (occluded) instead of counting against it. A valve block
  //    the prior put 1.59 mm off kept that start (inliers 0.959 against its fit's 0.953), its
  //    samples occluded 2283 times against the fit's 568; summed, the start's residual was 3007
  //    against the fit's 1664. A peg's block 2.3 mm off: inliers 0.926 at the start, 0.872 at
  //    the fit, which expects 10 217 samples against the start's 6 935.
  [[nodiscard]] bool fit_agrees_better(const DepthAgreement& fit, const DepthAgreement& start,
                                       double gain) const;

  // The depth test at X_WC_start and at its fit X_WC_fit, and whether the fit replaces the
  // start: it moved no more than crop_margin, expects at least min_expected samples and agrees
  // better (fit_agrees_better with `gain`).
  [[nodiscard]] FitJudgement judge_fit(const SurfaceSamples& samples, const Pose& X_WC_start,
                                       const Pose& X_WC_fit,
                                       std::span<const robot::RgbdImage> images,
                                       std::span<const PlacedShape> explained, double gain) const;

  [[nodiscard]] SurfaceSamples samples_for(const model::Shape& shape) const;

 private:
  // Each base's pose from its own fit and from the fits of the non-base components found in
  // place on it (in contact with it through components found in place, none of their
  // neighbours displaced or absent): all of them share the work piece's offset from its prior (a
  // part that moved on its own is displaced and left out), each counting by its fit's
  // information (work_piece_offset.hpp). A manifold seen on its top and long sides pins its
  // length weakly (its ends seen edge-on or not at all); fitted alone, it slid 9-15 mm along it
  // in the Panda's surveys, where the valve and the screws on it pin that direction.
  void refine_bases(const model::Assembly& prior, std::vector<Observation>& observations,
                    std::span<const Matrix6> information) const;

  LocalizerOptions options_;
};

}  // namespace maintbot::perception
