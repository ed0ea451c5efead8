#include "maintbot/perception/localization.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nanoflann.hpp>
#include <numeric>
#include <optional>

#include "maintbot/core/enum_names.hpp"
#include "maintbot/core/error.hpp"
#include "maintbot/perception/work_piece_offset.hpp"

namespace maintbot::perception {
namespace {

// nanoflann's dataset interface over a vector of points.
struct PointsAdaptor {
  const std::vector<Vector3>* points = nullptr;

  [[nodiscard]] std::size_t kdtree_get_point_count() const { return points->size(); }
  [[nodiscard]] double kdtree_get_pt(std::size_t i, std::size_t dim) const {
    return (*points)[i][static_cast<Eigen::Index>(dim)];
  }
  template <class Box>
  bool kdtree_get_bbox(Box& /*unused*/) const {
    return false;
  }
};

using KdTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointsAdaptor>,
                                        PointsAdaptor, 3, std::size_t>;

class PointIndex {
 public:
  explicit PointIndex(std::vector<Vector3> points)
      : points_(std::move(points)),
        adaptor_{&points_},
        tree_(3, adaptor_, nanoflann::KDTreeSingleIndexAdaptorParams(12)) {
    tree_.buildIndex();
  }
  PointIndex(const PointIndex&) = delete;
  PointIndex& operator=(const PointIndex&) = delete;

  // Index of the nearest point and its squared distance; false for an empty index.
  bool nearest(const Vector3& q, std::size_t& index, double& distance_sq) const {
    if (points_.empty()) return false;
    return tree_.knnSearch(q.data(), 1, &index, &distance_sq) == 1;
  }
  [[nodiscard]] const Vector3& point(std::size_t i) const { return points_[i]; }

 private:
  std::vector<Vector3> points_;
  PointsAdaptor adaptor_;
  KdTree tree_;
};

struct Pair {
  Vector3 p;  // model sample, in W at the current pose
  Vector3 n;  // its normal, in W
  Vector3 q;  // observed point
};

bool faces_a_camera(const Vector3& p_W, const Vector3& n_W, std::span<const Vector3> origins_W) {
  return std::any_of(origins_W.begin(), origins_W.end(),
                     [&](const Vector3& o) { return n_W.dot(o - p_W) > 0.0; });
}

// Gauss-Newton step of the point-to-plane objective sum (n·(p - q))^2 about the centre c, with
// p' = c + R(w)(p - c) + t; returns [t; w]. `planar`: only t_x, t_y and w_z move (a component
// standing on the table).
Vector6 point_to_plane_step(const std::vector<Pair>& pairs, const Vector3& c, bool planar) {
  Matrix6 A = Matrix6::Zero();
  Vector6 b = Vector6::Zero();
  for (const Pair& pr : pairs) {
    Vector6 J;
    J.head<3>() = pr.n;
    J.tail<3>() = (pr.p - c).cross(pr.n);
    const double r = pr.n.dot(pr.p - pr.q);
    A.noalias() += J * J.transpose();
    b.noalias() -= J * r;
  }
  // Damping keeps unobservable directions (a cylinder's spin) where they are.
  A.diagonal().array() += 1e-9 * std::max(A.trace(), 1e-12) + 1e-12;
  if (planar) {
    for (const Eigen::Index k : {2, 3, 4}) {  // t_z, w_x, w_y held
      A.row(k).setZero();
      A.col(k).setZero();
      A(k, k) = 1.0;
      b(k) = 0.0;
    }
  }
  return A.ldlt().solve(b);
}

Pose apply_step(const Pose& X, const Vector6& step, const Vector3& c) {
  Pose out = motion_about(step, c) * X;
  // Re-orthonormalise against drift over many small steps.
  out.linear() = Eigen::Quaterniond(out.linear()).normalized().toRotationMatrix();
  return out;
}

}  // namespace

std::string_view to_string(ComponentStatus status) {
  static constexpr std::array<std::string_view, 4> kNames{"present", "displaced", "absent",
                                                          "unobserved"};
  return name_of(status, kNames);
}

Scene make_scene(std::vector<robot::RgbdImage> images, const DepthToCloudOptions& options) {
  Scene scene;
  for (const robot::RgbdImage& image : images) {
    const PointCloud cloud = depth_to_cloud(image, options);
    scene.points_W.insert(scene.points_W.end(), cloud.points_W.begin(), cloud.points_W.end());
    scene.normals_W.insert(scene.normals_W.end(), cloud.normals_W.begin(), cloud.normals_W.end());
    scene.origins_W.push_back(cloud.p_WO);
  }
  scene.images = std::move(images);
  return scene;
}

Localizer::Localizer(LocalizerOptions options) : options_(std::move(options)) {
  if (options_.gate_schedule.empty() || !(options_.sample_spacing > 0.0) ||
      options_.max_samples == 0) {
    throw InputError({}, "localizer needs a gate schedule, a positive spacing and samples");
  }
}

SurfaceSamples Localizer::samples_for(const model::Shape& shape) const {
  const double coarse = std::sqrt(surface_area(shape) / static_cast<double>(options_.max_samples));
  return sample_surface(shape, std::max(options_.sample_spacing, coarse));
}

ShapeFit Localizer::register_shape(const SurfaceSamples& samples, const Pose& X_WC_initial,
                                   std::span<const Vector3> target_W,
                                   std::span<const Vector3> target_normals_W,
                                   std::span<const Vector3> origins_W, bool planar) const {
  ShapeFit fit;
  fit.X_WC = X_WC_initial;
  if (target_W.empty() || samples.points_C.empty()) return fit;
  const PointIndex target(std::vector<Vector3>(target_W.begin(), target_W.end()));
  const PointIndex model(samples.points_C);
  std::vector<Pair> pairs;
  pairs.reserve(samples.points_C.size() + target_W.size());
  const double cos_min = options_.normal_agreement;
  for (const double gate : options_.gate_schedule) {
    const double gate_sq = gate * gate;
    for (int it = 0; it < options_.iterations_per_stage; ++it) {
      pairs.clear();
      const Pose& X = fit.X_WC;
      const Rotation& R = X.linear();
      // Model to data: the samples a camera could see.
      for (std::size_t i = 0; i < samples.points_C.size(); ++i) {
        const Vector3 p = X * samples.points_C[i];
        const Vector3 n = R * samples.normals_C[i];
        if (!faces_a_camera(p, n, origins_W)) continue;
        std::size_t j = 0;
        double d_sq = 0.0;
        if (!target.nearest(p, j, d_sq) || d_sq > gate_sq) continue;
        const Vector3& n_obs = target_normals_W[j];
        if (!n_obs.isZero() && n_obs.dot(n) < cos_min) continue;
        pairs.push_back({p, n, target_W[j]});
      }
      // Data to model: observed points near the surface.
      const Pose X_CW = X.inverse();
      for (std::size_t j = 0; j < target_W.size(); ++j) {
        const Vector3 q_C = X_CW * target_W[j];
        std::size_t i = 0;
        double d_sq = 0.0;
        if (!model.nearest(q_C, i, d_sq) || d_sq > gate_sq) continue;
        const Vector3 n = R * samples.normals_C[i];
        const Vector3& n_obs = target_normals_W[j];
        if (!n_obs.isZero() && n_obs.dot(n) < cos_min) continue;
        pairs.push_back({X * samples.points_C[i], n, target_W[j]});
      }
      ++fit.iterations;
      if (pairs.size() < 6) break;
      const Vector6 step = point_to_plane_step(pairs, X.translation(), planar);
      fit.X_WC = apply_step(X, step, X.translation());
      if (step.head<3>().norm() < 1e-6 && step.tail<3>().norm() < 1e-5) break;
    }
  }
  // Quality over the final gate's correspondences at the final pose.
  double sum_sq = 0.0;
  for (const Pair& pr : pairs) {
    const double r = pr.n.dot(pr.p - pr.q);
    sum_sq += r * r;
    Vector6 J;
    J.head<3>() = pr.n;
    J.tail<3>() = pr.p.cross(pr.n);
    fit.information.noalias() += J * J.transpose();
  }
  fit.correspondences = pairs.size();
  fit.rms_m = pairs.empty() ? 0.0 : std::sqrt(sum_sq / static_cast<double>(pairs.size()));
  return fit;
}

bool Localizer::fit_agrees_better(const DepthAgreement& fit, const DepthAgreement& start,
                                  double gain) const {
  if (gain > 0.0) return fit.inlier_fraction >= start.inlier_fraction + gain;
  if (fit.residuals.size() != start.residuals.size() ||
      fit.inlier_fraction < start.inlier_fraction - options_.fit_inlier_loss) {
    return false;
  }
  double at_fit = 0.0;
  double at_start = 0.0;
  for (std::size_t i = 0; i < fit.residuals.size(); ++i) {
    const float f = fit.residuals[i];
    const float s = start.residuals[i];
    if (f < 0.0F && s < 0.0F) continue;
    at_fit += f < 0.0F ? 1.0 : f;
    at_start += s < 0.0F ? 1.0 : s;
  }
  return at_fit <= at_start * (1.0 + options_.fit_tie_residual);
}

FitJudgement Localizer::judge_fit(const SurfaceSamples& samples, const Pose& X_WC_start,
                                  const Pose& X_WC_fit, std::span<const robot::RgbdImage> images,
                                  std::span<const PlacedShape> explained, double gain) const {
  FitJudgement j;
  j.at_start = agreement(samples, X_WC_start, images, explained);
  if (translation_distance(X_WC_fit, X_WC_start) <= options_.crop_margin) {
    j.at_fit = agreement(samples, X_WC_fit, images, explained);
  }
  // A pose that expects fewer than min_expected samples is no evidence either way.
  j.take_fit = j.at_fit.expected >= options_.min_expected &&
               fit_agrees_better(j.at_fit, j.at_start, gain);
  return j;
}

DepthAgreement Localizer::agreement(const SurfaceSamples& samples, const Pose& X_WC,
                                    std::span<const robot::RgbdImage> images,
                                    std::span<const PlacedShape> explained) const {
  DepthAgreement a;
  a.residuals.assign(images.size() * samples.points_C.size(), DepthAgreement::kNotExpected);
  std::size_t inliers = 0;
  const double tol = options_.depth_tolerance;
  std::vector<bool> distinct(samples.points_C.size(), true);
  for (const PlacedShape& other : explained) {
    const Pose X_OC = other.X_WC.inverse() * X_WC;
    for (std::size_t i = 0; i < samples.points_C.size(); ++i) {
      if (distinct[i] && distance_to_surface(other.shape, X_OC * samples.points_C[i]) <
                             options_.explained_distance) {
        distinct[i] = false;
      }
    }
  }
  for (std::size_t k = 0; k < images.size(); ++k) {
    const robot::RgbdImage& image = images[k];
    const Pose X_CW = image.X_WC.inverse() * X_WC;     // component to camera
    const Vector3 o_C = X_CW.inverse().translation();  // camera origin in the component frame
    const robot::CameraIntrinsics& K = image.intrinsics;
    for (std::size_t i = 0; i < samples.points_C.size(); ++i) {
      if (!distinct[i] || samples.normals_C[i].dot(o_C - samples.points_C[i]) <= 0.0) continue;
      const Vector3 p_C = X_CW * samples.points_C[i];
      int u = 0;
      int v = 0;
      if (!project(K, p_C, u, v)) continue;
      const double measured =
          image.depth_m[static_cast<std::size_t>(v) * static_cast<std::size_t>(K.width) +
                        static_cast<std::size_t>(u)];
      if (measured > 0.0 && measured < p_C.z() - tol) continue;  // occluded by something nearer
      ++a.expected;
      const bool seen = measured > 0.0;
      const double error = seen ? std::abs(measured - p_C.z()) : tol;
      if (seen && error <= tol) ++inliers;
      const double truncated = std::min(error, tol) / tol;
      a.residuals[k * samples.points_C.size() + i] = static_cast<float>(truncated * truncated);
    }
  }
  if (a.expected > 0) {
    a.inlier_fraction = static_cast<double>(inliers) / static_cast<double>(a.expected);
  }
  return a;
}

namespace {

// m out along a sample's normal to test whether a neighbour in contact covers it.
constexpr double kCoveredProbe = 0.001;

// Whether `test(own feature, the neighbour's feature, the neighbour's registered pose)` holds for
// a contact of c with a registered neighbour, of one of the kinds `axial` picks (screwed and
// concentric, or planar).
template <class Test>
bool any_registered_contact(const model::Assembly& prior, std::size_t c,
                            std::span<const std::optional<Pose>> found, bool axial, Test test) {
  for (const std::size_t k : prior.contacts_of(c)) {
    const model::Contact& contact = prior.contact(k);
    const bool is_axial = contact.type == model::ContactType::kScrewed ||
                          contact.type == model::ContactType::kConcentric;
    if (is_axial != axial || (!axial && contact.type != model::ContactType::kPlanar)) continue;
    const std::size_t other = contact.other(c);
    if (!found[other]) continue;
    const bool c_is_a = contact.component_a == c;
    const model::Feature& own =
        prior.component(c).features[c_is_a ? contact.feature_a : contact.feature_b];
    const model::Feature& theirs =
        prior.component(other).features[c_is_a ? contact.feature_b : contact.feature_a];
    if (test(own, theirs, *found[other])) return true;
  }
  return false;
}

// Whether component c at X_WC tilts its axis more than `max_tilt` off the axis of a registered
// neighbour it sits in (a screwed or concentric contact): a screw's head is a few millimetres of
// surface, and ICP tilted a present panel screw 12-17 degrees in its thread at no cost in fit,
// a pose its thread cannot have (the trial then ended on the contradicted contacts).
bool tilts_off_axis(const model::Assembly& prior, std::size_t c, const Pose& X_WC,
                    std::span<const std::optional<Pose>> found, double max_tilt) {
  return any_registered_contact(
      prior, c, found, true,
      [&](const model::Feature& own, const model::Feature& host, const Pose& X_WH) {
        const Vector3 a_W = X_WC.linear() * own.n_C;
        const Vector3 b_W = X_WH.linear() * host.n_C;
        return std::acos(std::min(1.0, std::abs(a_W.dot(b_W)))) > max_tilt;
      });
}

// Whether component c at X_WC sinks more than `max_sink` into a registered neighbour it rests on
// (a planar contact: c's face must stay on or above the neighbour's). A screw head is a few
// millimetres of surface above a flat plate: where the screw is missing, ICP slid the head down
// into the plate until its top lay on the plate's, within the depth tolerance, and called it
// present.
bool sinks_into_support(const model::Assembly& prior, std::size_t c, const Pose& X_WC,
                        std::span<const std::optional<Pose>> found, double max_sink) {
  return any_registered_contact(
      prior, c, found, false,
      [&](const model::Feature& own, const model::Feature& support, const Pose& X_WS) {
        const Vector3 n_W = X_WS.linear() * support.n_C;  // out of the support
        return (X_WS * support.p_CF - X_WC * own.p_CF).dot(n_W) > max_sink;
      });
}

// The prior pose of c moved as its largest registered removable neighbour moved from its prior,
// when that neighbour was found in place (within the prior's uncertainty: the work piece's own
// offset, which c shares); a displaced neighbour says nothing about c, which may have stayed.
Pose start_pose(const model::Assembly& prior, std::size_t c,
                const std::vector<std::optional<Pose>>& found) {
  std::optional<std::size_t> best;
  for (const std::size_t k : prior.contacts_of(c)) {
    const std::size_t other = prior.contact(k).other(c);
    if (!found[other] || prior.component(other).is_base()) continue;
    if (!best || volume(prior.component(other).shape) > volume(prior.component(*best).shape)) {
      best = other;
    }
  }
  if (!best) return prior.X_WC(c);
  return *found[*best] * prior.X_WC(*best).inverse() * prior.X_WC(c);
}

// Whether a registered pose is beyond the displacement thresholds from the prior. A cylinder's
// turn about its own axis is neither observable nor a displacement.
bool moved_from_prior(const model::Shape& shape, const Observation& obs,
                      const LocalizerOptions& options) {
  const double turned =
      shape.type == model::ShapeType::kCylinder
          ? std::acos(std::clamp(obs.X_WC.linear().col(2).dot(obs.X_WC_prior.linear().col(2)),
                                 -1.0, 1.0))
          : rotation_angle(obs.X_WC, obs.X_WC_prior);
  return translation_distance(obs.X_WC, obs.X_WC_prior) > options.displaced_distance ||
         turned > options.displaced_angle;
}

}  // namespace

std::vector<Observation> Localizer::localize(const model::Assembly& prior,
                                             const Scene& scene) const {
  const std::size_t n = prior.components().size();
  // What stands on the table in the prior: its lowest point within a millimetre of the lowest of
  // all (the table top the assembly stands on).
  std::vector<double> lowest(n, 0.0);
  for (std::size_t c = 0; c < n; ++c) {
    const SurfaceSamples s = samples_for(prior.component(c).shape);
    double z = std::numeric_limits<double>::infinity();
    for (const Vector3& p : s.points_C) z = std::min(z, (prior.X_WC(c) * p).z());
    lowest[c] = z;
  }
  const double table_z = n > 0 ? *std::min_element(lowest.begin(), lowest.end()) : 0.0;
  std::vector<Observation> observations(n);
  // Largest first: their surfaces explain the points smaller neighbours must not use.
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return volume(prior.component(a).shape) > volume(prior.component(b).shape);
  });
  std::vector<bool> explained(scene.points_W.size(), false);
  std::vector<PlacedShape> registered;
  std::vector<std::optional<Pose>> found(n);  // registered in place, by component
  std::vector<Matrix6> information(n, Matrix6::Zero());
  std::vector<Vector3> target;
  std::vector<Vector3> target_normals;
  for (const std::size_t c : order) {
    const model::Component& component = prior.component(c);
    Observation& obs = observations[c];
    obs.component = c;
    obs.name = component.name;
    obs.X_WC_prior = prior.X_WC(c);
    obs.X_WC = obs.X_WC_prior;
    // Registration from one start: the fit replaces the start where the images agree with it
    // at least as well (fit_agrees_better; from a seeded start, `gain` more of the expected
    // surface).
    struct Attempt {
      Pose X_WC = Pose::Identity();
      double inliers = 0.0;
      std::size_t expected = 0;
      std::size_t most_expected = 0;  // at the start or the fit
      ShapeFit fit;
      // X_WC explains enough of the surface to say where the component is (the fit, or the
      // start kept on the images' evidence), not a seed too thin to tell.
      bool evidence = false;
    };
    const auto attempt = [&](const Pose& X_WC_start, double gain) {
      // Samples buried in a registered neighbour (a screw's shank in its block) cannot be seen;
      // left in, the camera-facing ones pull the fit sideways onto that neighbour's edges.
      // Nor can the faces a neighbour lies on: where the model puts the neighbours in contact
      // (relative to this start), a sample that a millimetre out along its normal is inside one
      // of them is covered (a face a side only touches along an edge stays). Left in, the
      // panel's housing top under the plate matched the plate's top and lifted the housing by
      // the plate's 6 mm.
      // Registered neighbours (larger ones) hide what they bury, above; this is for the smaller
      // ones that come later.
      std::vector<PlacedShape> covering;
      for (const std::size_t k : prior.contacts_of(c)) {
        const std::size_t other = prior.contact(k).other(c);
        if (found[other]) continue;
        covering.push_back({prior.component(other).shape,
                            X_WC_start * obs.X_WC_prior.inverse() * prior.X_WC(other)});
      }
      SurfaceSamples samples;
      const SurfaceSamples all = samples_for(component.shape);
      for (std::size_t i = 0; i < all.points_C.size(); ++i) {
        const Vector3 p_W = X_WC_start * all.points_C[i];
        const bool hidden = std::any_of(registered.begin(), registered.end(), [&](const auto& r) {
          return buried(r.shape, r.X_WC.inverse() * p_W, options_.explained_distance);
        });
        const Vector3 p_out_W = p_W + X_WC_start.linear() * (kCoveredProbe * all.normals_C[i]);
        const bool covered = std::any_of(covering.begin(), covering.end(), [&](const auto& o) {
          return buried(o.shape, o.X_WC.inverse() * p_out_W, 0.0);
        });
        if (hidden || covered) continue;
        samples.points_C.push_back(all.points_C[i]);
        samples.normals_C.push_back(all.normals_C[i]);
      }
      const double crop = bounding_radius(component.shape) + options_.crop_margin;
      target.clear();
      target_normals.clear();
      for (std::size_t j = 0; j < scene.points_W.size(); ++j) {
        if (explained[j] || (scene.points_W[j] - X_WC_start.translation()).norm() > crop) continue;
        target.push_back(scene.points_W[j]);
        target_normals.push_back(scene.normals_W[j]);
      }
      Attempt a;
      a.fit = register_shape(samples, X_WC_start, target, target_normals, scene.origins_W);
      // A component standing on the table cannot tilt off it: a fit that tilts it by more than
      // max_axis_tilt (a base whose top is covered, seen by its sides only, slid and tipped by
      // 9 mm and 5 degrees) is made again in the table's plane, x, y and the turn about z.
      const Eigen::Matrix3d R_turn = a.fit.X_WC.linear() * X_WC_start.linear().transpose();
      const double tilt = std::acos(std::clamp(R_turn(2, 2), -1.0, 1.0));
      if (lowest[c] < table_z + 1e-3 && tilt > options_.max_axis_tilt) {
        a.fit = register_shape(samples, X_WC_start, target, target_normals, scene.origins_W,
                               true);
      }
      const FitJudgement judged =
          judge_fit(samples, X_WC_start, a.fit.X_WC, scene.images, registered, gain);
      a.most_expected = std::max(judged.at_start.expected, judged.at_fit.expected);
      const bool take_fit =
          judged.take_fit &&
          !sinks_into_support(prior, c, a.fit.X_WC, found, options_.max_sink) &&
          !tilts_off_axis(prior, c, a.fit.X_WC, found, options_.max_axis_tilt);
      const DepthAgreement& kept = take_fit ? judged.at_fit : judged.at_start;
      a.X_WC = take_fit ? a.fit.X_WC : X_WC_start;
      a.inliers = kept.inlier_fraction;
      a.expected = kept.expected;
      a.evidence = a.expected >= options_.min_expected;
      return a;
    };
    // From the prior, and from where the largest registered removable neighbour it touches says
    // (parts sit on and in each other: a screw moves with the block it holds). A screw head's
    // few points let ICP slide and tilt it by millimetres at no cost in fit quality, so from
    // that seeded start its own fit must explain clearly more (seeded_fit_gain); the start
    // that explains more of the surface wins (the seed, when the neighbour carried it along).
    // The seed is the better guess where its own view is no worse, or too thin to tell either
    // way: a valve screw's head seen past the block's top leaves a handful of samples, and the
    // prior start kept instead was 1.4 mm off, beyond the bit's reach. Its evidence of
    // presence is then both starts' samples pooled: the prior start's alone, 2.9 mm off where
    // the block had moved, saw 6 of 19 samples and called a screw absent whose 7 samples at the
    // seed all agreed.
    Attempt best = attempt(obs.X_WC_prior, 0.0);
    const Pose X_WC_seed = start_pose(prior, c, found);
    if (!X_WC_seed.isApprox(obs.X_WC_prior)) {
      Attempt seeded = attempt(X_WC_seed, options_.seeded_fit_gain);
      const bool thin = seeded.expected < options_.min_expected;
      if (thin || seeded.inliers >= best.inliers) {
        if (thin) {
          const double agreeing = seeded.inliers * static_cast<double>(seeded.expected) +
                                  best.inliers * static_cast<double>(best.expected);
          seeded.expected += best.expected;
          seeded.inliers =
              seeded.expected == 0 ? 0.0 : agreeing / static_cast<double>(seeded.expected);
        }
        seeded.most_expected = std::max(seeded.most_expected, best.most_expected);
        best = std::move(seeded);
      }
    }
    // Evidence of the work piece's offset only where the images support the pose (the fit's
    // information stands for how well they pin it there).
    if (best.evidence) information[c] = best.fit.information;
    obs.rms_m = best.fit.rms_m;
    obs.correspondences = best.fit.correspondences;
    obs.iterations = best.fit.iterations;
    if (best.most_expected < options_.min_expected) {
      obs.status = ComponentStatus::kUnobserved;
      continue;
    }
    obs.inlier_fraction = best.inliers;
    obs.expected_samples = best.expected;
    if (obs.inlier_fraction < options_.absent_below) {
      obs.status = ComponentStatus::kAbsent;
      continue;
    }
    obs.X_WC = best.X_WC;
    obs.status = moved_from_prior(component.shape, obs, options_) ? ComponentStatus::kDisplaced
                                                                  : ComponentStatus::kPresent;
    registered.push_back({component.shape, obs.X_WC});
    found[c] = obs.X_WC;
    const Pose X_CW = obs.X_WC.inverse();
    for (std::size_t j = 0; j < scene.points_W.size(); ++j) {
      if (!explained[j] && distance_to_surface(component.shape, X_CW * scene.points_W[j]) <
                               options_.explained_distance) {
        explained[j] = true;
      }
    }
  }
  refine_bases(prior, observations, information);
  return observations;
}

void Localizer::refine_bases(const model::Assembly& prior, std::vector<Observation>& observations,
                             std::span<const Matrix6> information) const {
  for (Observation& base : observations) {
    const bool registered =
        base.status == ComponentStatus::kPresent || base.status == ComponentStatus::kDisplaced;
    if (!prior.component(base.component).is_base() || !registered) continue;
    // The components found in place that rest on the base through components found in place,
    // none of whose neighbours moved or went missing: a hose in a displaced valve moved with the
    // valve, within the thresholds that would make it displaced itself, and the screw the valve
    // turned about (issue 8's variant) may have moved with it in its bore; they say nothing about
    // the base.
    // (A base's own status is not a neighbour's disturbance: its fit alone is what is in doubt.)
    const auto undisturbed = [&](std::size_t c) {
      for (const std::size_t k : prior.contacts_of(c)) {
        const std::size_t other = prior.contact(k).other(c);
        const ComponentStatus s = observations[other].status;
        if (prior.component(other).is_base()) continue;
        if (s == ComponentStatus::kDisplaced || s == ComponentStatus::kAbsent) return false;
      }
      return true;
    };
    std::vector<bool> reached(observations.size(), false);
    std::vector<std::size_t> frontier{base.component};
    reached[base.component] = true;
    std::vector<OffsetEstimate> in_place;
    while (!frontier.empty()) {
      const std::size_t c = frontier.back();
      frontier.pop_back();
      for (const std::size_t k : prior.contacts_of(c)) {
        const std::size_t other = prior.contact(k).other(c);
        const Observation& o = observations[other];
        if (reached[other] || o.status != ComponentStatus::kPresent ||
            prior.component(other).is_base() || !undisturbed(other)) {
          continue;
        }
        reached[other] = true;
        frontier.push_back(other);
        in_place.push_back({o.X_WC * o.X_WC_prior.inverse(), information[other]});
      }
    }
    const OffsetEstimate own{base.X_WC * base.X_WC_prior.inverse(), information[base.component]};
    base.X_WC = fuse_offsets(own, in_place, base.X_WC_prior.translation()) * base.X_WC_prior;
    base.status = moved_from_prior(prior.component(base.component).shape, base, options_)
                      ? ComponentStatus::kDisplaced
                      : ComponentStatus::kPresent;
  }
}

}  // namespace maintbot::perception
