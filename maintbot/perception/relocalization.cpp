#include "maintbot/perception/relocalization.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>

#include "maintbot/perception/shape_surface.hpp"

namespace maintbot::perception {
namespace {

// Voxel size of the clustering (m): points of one part lie closer than this to a neighbour.
constexpr double kClusterCell = 0.006;
// Fewer points than this are noise or a sliver of something else.
constexpr std::size_t kMinClusterPoints = 30;
// At most this many clusters (the largest) give starts.
constexpr std::size_t kMaxClusters = 3;
// m above the table below which a point is the table's when clustering: four sigma of a 1 mm
// depth noise (at the explained distance, 2.5 sigma, the table's stray points joined every part
// into one cluster the size of the view).
constexpr double kTableMargin = 0.004;

// The share of a cluster's points its size and top are taken over (the rest are strays).
constexpr double kInlierQuantile = 0.97;

double quantile(std::vector<double>& values, double q) {
  const auto k = static_cast<std::ptrdiff_t>(q * static_cast<double>(values.size() - 1));
  std::nth_element(values.begin(), values.begin() + k, values.end());
  return values[static_cast<std::size_t>(k)];
}

bool explained_by(std::span<const PlacedShape> known, const Vector3& p_W, double distance) {
  return std::any_of(known.begin(), known.end(), [&](const PlacedShape& k) {
    return distance_to_surface(k.shape, k.X_WC.inverse() * p_W) < distance;
  });
}

// The points no known surface or the table explains, within the search radius of the belief.
std::vector<Vector3> unexplained_points(const Localizer& localizer,
                                        const RelocalizationQuery& query, const Scene& scene) {
  const double explained = localizer.options().explained_distance;
  const Vector3 centre = query.X_WC_belief.translation();
  std::vector<Vector3> points;
  for (const Vector3& p : scene.points_W) {
    if (p.z() < query.table_z + kTableMargin) continue;
    if ((p - centre).head<2>().norm() > query.search_radius) continue;
    if (!explained_by(query.known, p, explained)) points.push_back(p);
  }
  return points;
}

// Connected groups of points on a voxel grid (26-neighbourhood), the largest first.
std::vector<std::vector<Vector3>> clusters_of(const std::vector<Vector3>& points) {
  using Key = std::array<long, 3>;
  std::map<Key, std::vector<std::size_t>> cells;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Key k{std::lround(std::floor(points[i].x() / kClusterCell)),
                std::lround(std::floor(points[i].y() / kClusterCell)),
                std::lround(std::floor(points[i].z() / kClusterCell))};
    cells[k].push_back(i);
  }
  std::map<Key, bool> visited;
  std::vector<std::vector<Vector3>> clusters;
  for (const auto& [seed, members] : cells) {
    if (visited[seed]) continue;
    std::vector<Key> stack{seed};
    visited[seed] = true;
    std::vector<Vector3> cluster;
    while (!stack.empty()) {
      const Key k = stack.back();
      stack.pop_back();
      for (const std::size_t i : cells.at(k)) cluster.push_back(points[i]);
      for (long dx = -1; dx <= 1; ++dx) {
        for (long dy = -1; dy <= 1; ++dy) {
          for (long dz = -1; dz <= 1; ++dz) {
            const Key n{k[0] + dx, k[1] + dy, k[2] + dz};
            if (!cells.contains(n) || visited[n]) continue;
            visited[n] = true;
            stack.push_back(n);
          }
        }
      }
    }
    if (cluster.size() >= kMinClusterPoints) clusters.push_back(std::move(cluster));
  }
  std::sort(clusters.begin(), clusters.end(),
            [](const auto& a, const auto& b) { return a.size() > b.size(); });
  if (clusters.size() > kMaxClusters) clusters.resize(kMaxClusters);
  return clusters;
}

// Half the shape's extent along its own unit axis a_C.
double half_extent(const model::Shape& shape, const Vector3& a_C) {
  if (shape.type == model::ShapeType::kCylinder) {
    const double along = std::abs(a_C.z());
    const double across = std::sqrt(std::max(0.0, 1.0 - along * along));
    return 0.5 * shape.length * along + shape.radius * across;
  }
  return 0.5 * (shape.box_size.array() * a_C.array().abs()).sum();
}

// R turned by the least rotation that makes its most vertical own axis vertical.
Rotation levelled(const Rotation& R) {
  Eigen::Index axis = 0;
  (R.row(2).cwiseAbs()).maxCoeff(&axis);
  const Vector3 a_W = R.col(axis);
  const Vector3 up = a_W.z() >= 0.0 ? Vector3::UnitZ() : Vector3(-Vector3::UnitZ());
  return Eigen::Quaterniond::FromTwoVectors(a_W, up).toRotationMatrix() * R;
}

}  // namespace

std::vector<Pose> relocalization_starts(const Localizer& localizer,
                                        const RelocalizationQuery& query, const Scene& scene) {
  std::vector<Pose> starts{query.X_WC_belief};
  if (query.search_radius <= 0.0) return starts;
  const double largest = bounding_radius(query.shape) + 2.0 * kClusterCell;
  for (const std::vector<Vector3>& cluster :
       clusters_of(unexplained_points(localizer, query, scene))) {
    Vector3 mean = Vector3::Zero();
    for (const Vector3& p : cluster) mean += p;
    mean /= static_cast<double>(cluster.size());
    // Its size and top without the few stray points at depth edges that joined it.
    std::vector<double> reach, height;
    for (const Vector3& p : cluster) {
      reach.push_back((p - mean).head<2>().norm());
      height.push_back(p.z());
    }
    if (quantile(reach, kInlierQuantile) > largest) continue;  // not one part of this size
    const double top = quantile(height, kInlierQuantile);
    // A part that fell lies no higher than it was (what is higher is, e.g., the gripper's
    // fingers in front of the camera).
    if (top > query.X_WC_belief.translation().z() + bounding_radius(query.shape)) continue;
    // Standing on whatever is under the points' top, as the belief had it but level.
    Pose upright = Pose::Identity();
    upright.linear() = levelled(query.X_WC_belief.linear());
    const Vector3 up_C = upright.linear().transpose() * Vector3::UnitZ();
    upright.translation() = Vector3(mean.x(), mean.y(), top - half_extent(query.shape, up_C));
    starts.push_back(upright);
    if (query.shape.type != model::ShapeType::kCylinder) continue;
    // Lying along the cluster's long horizontal direction.
    Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
    for (const Vector3& p : cluster) {
      const Eigen::Vector2d d = (p - mean).head<2>();
      cov += d * d.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
    const Eigen::Vector2d long_axis = eig.eigenvectors().col(1);
    Pose lying = Pose::Identity();
    const Vector3 z(long_axis.x(), long_axis.y(), 0.0);
    lying.linear().col(2) = z;
    lying.linear().col(0) = Vector3::UnitZ();
    lying.linear().col(1) = z.cross(Vector3::UnitZ());
    // Along its axis a cylinder is pinned by its end faces alone, which ICP does not pull far:
    // the start's centre is the middle of the points' span along the axis, and the part with
    // either seen end where the span ends (the other may be hidden).
    std::vector<double> along;
    for (const Vector3& p : cluster) along.push_back((p - mean).dot(z));
    const double s_max = quantile(along, kInlierQuantile);
    const double s_min = quantile(along, 1.0 - kInlierQuantile);
    const double half = 0.5 * query.shape.length;
    for (const double s : {0.5 * (s_min + s_max), s_min + half, s_max - half}) {
      const Vector3 c = mean + s * z;
      lying.translation() = Vector3(c.x(), c.y(), top - query.shape.radius);
      starts.push_back(lying);
    }
  }
  return starts;
}

Observation relocalize(const Localizer& localizer, const RelocalizationQuery& query,
                       const Scene& scene) {
  const LocalizerOptions& options = localizer.options();
  Observation obs;
  obs.component = query.component;
  obs.name = query.name;
  obs.X_WC_prior = query.X_WC_belief;
  obs.X_WC = query.X_WC_belief;
  // The target: every point no known surface explains (nor the table).
  std::vector<Vector3> free_points, free_normals;
  for (std::size_t j = 0; j < scene.points_W.size(); ++j) {
    const Vector3& p = scene.points_W[j];
    if (p.z() < query.table_z + options.explained_distance) continue;
    if (explained_by(query.known, p, options.explained_distance)) continue;
    free_points.push_back(p);
    free_normals.push_back(scene.normals_W[j]);
  }
  const SurfaceSamples all = localizer.samples_for(query.shape);
  const double crop = bounding_radius(query.shape) + options.crop_margin;
  double best_inliers = -1.0;
  double best_explained = -1.0;
  std::size_t most_expected = 0;
  std::vector<Vector3> target, target_normals;
  for (const Pose& start : relocalization_starts(localizer, query, scene)) {
    // Samples buried in a known neighbour cannot be seen (a screw's shank in its block).
    SurfaceSamples samples;
    for (std::size_t i = 0; i < all.points_C.size(); ++i) {
      const Vector3 p_W = start * all.points_C[i];
      const bool hidden = std::any_of(query.known.begin(), query.known.end(), [&](const auto& k) {
        return buried(k.shape, k.X_WC.inverse() * p_W, options.explained_distance);
      });
      if (hidden || p_W.z() < query.table_z) continue;
      samples.points_C.push_back(all.points_C[i]);
      samples.normals_C.push_back(all.normals_C[i]);
    }
    target.clear();
    target_normals.clear();
    for (std::size_t j = 0; j < free_points.size(); ++j) {
      if ((free_points[j] - start.translation()).norm() > crop) continue;
      target.push_back(free_points[j]);
      target_normals.push_back(free_normals[j]);
    }
    const ShapeFit fit =
        localizer.register_shape(samples, start, target, target_normals, scene.origins_W);
    const FitJudgement judged =
        localizer.judge_fit(samples, start, fit.X_WC, scene.images, query.known, 0.0);
    const bool take_fit = judged.take_fit;
    const DepthAgreement& kept = take_fit ? judged.at_fit : judged.at_start;
    const double inliers = kept.inlier_fraction;
    const std::size_t expected = kept.expected;
    most_expected = std::max({most_expected, judged.at_start.expected, judged.at_fit.expected});
    // The most of its surface explained wins: a fraction of a few samples (a sliver of another
    // part that a lying start fits) is not more evidence than most of a well-seen surface.
    const double explained = inliers * static_cast<double>(expected);
    if (expected < options.min_expected || explained <= best_explained) continue;
    best_explained = explained;
    best_inliers = inliers;
    obs.X_WC = take_fit ? fit.X_WC : start;
    obs.inlier_fraction = inliers;
    obs.expected_samples = expected;
    obs.rms_m = fit.rms_m;
    obs.correspondences = fit.correspondences;
    obs.iterations = fit.iterations;
  }
  if (most_expected < options.min_expected || best_inliers < 0.0) {
    obs.status = ComponentStatus::kUnobserved;
    obs.X_WC = query.X_WC_belief;
    return obs;
  }
  if (obs.inlier_fraction < options.absent_below) {
    obs.status = ComponentStatus::kAbsent;
    obs.X_WC = query.X_WC_belief;
    return obs;
  }
  const double turned =
      query.shape.type == model::ShapeType::kCylinder
          ? std::acos(std::clamp(obs.X_WC.linear().col(2).dot(obs.X_WC_prior.linear().col(2)),
                                 -1.0, 1.0))
          : rotation_angle(obs.X_WC, obs.X_WC_prior);
  const bool moved = translation_distance(obs.X_WC, obs.X_WC_prior) > options.displaced_distance ||
                     turned > options.displaced_angle;
  obs.status = moved ? ComponentStatus::kDisplaced : ComponentStatus::kPresent;
  return obs;
}

}  // namespace maintbot::perception
