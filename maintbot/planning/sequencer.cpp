#include "maintbot/planning/sequencer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace maintbot::planning {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Nearest-neighbour queries with deletion over points bucketed in an xy grid (about two points
// a cell). 3-D distances are at least the xy distances, which bounds the ring search; the grid
// is rebuilt when three quarters of its points are gone, so sparse late queries stay cheap.
class NearestGrid {
 public:
  NearestGrid(std::span<const Vector3> points, std::vector<std::size_t> ids)
      : points_(points), alive_(std::move(ids)) {
    build();
  }

  [[nodiscard]] std::size_t remaining() const { return alive_count_; }

  std::size_t pop_nearest(const Vector3& q) {
    if (alive_count_ * 4 < built_count_ && built_count_ > 64) build();
    const auto [cx, cy] = cell_of(q);
    double best = kInf;
    std::size_t best_cell = 0, best_slot = 0;
    const long max_ring = std::max(gx_, gy_);
    for (long r = 0; r <= max_ring; ++r) {
      for (long ix = cx - r; ix <= cx + r; ++ix) {
        if (ix < 0 || ix >= gx_) continue;
        const bool edge_column = ix == cx - r || ix == cx + r;
        for (long iy = cy - r; iy <= cy + r; iy += edge_column ? 1 : std::max<long>(1, 2 * r)) {
          if (iy < 0 || iy >= gy_) continue;
          const std::size_t cell = static_cast<std::size_t>(ix * gy_ + iy);
          const std::vector<std::size_t>& bucket = cells_[cell];
          for (std::size_t s = 0; s < bucket.size(); ++s) {
            const double d = (points_[bucket[s]] - q).squaredNorm();
            if (d < best) best = d, best_cell = cell, best_slot = s;
          }
        }
      }
      const double ring_bound = static_cast<double>(r) * h_;
      if (best < kInf && best <= ring_bound * ring_bound) break;
    }
    std::vector<std::size_t>& bucket = cells_[best_cell];
    const std::size_t id = bucket[best_slot];
    bucket[best_slot] = bucket.back();
    bucket.pop_back();
    --alive_count_;
    return id;
  }

 private:
  void build() {
    std::vector<std::size_t> ids;
    ids.reserve(alive_count_ ? alive_count_ : alive_.size());
    if (cells_.empty()) {
      ids = alive_;
    } else {
      for (const auto& bucket : cells_) ids.insert(ids.end(), bucket.begin(), bucket.end());
    }
    Eigen::Vector2d lo(kInf, kInf), hi(-kInf, -kInf);
    for (const std::size_t id : ids) {
      lo = lo.cwiseMin(points_[id].head<2>());
      hi = hi.cwiseMax(points_[id].head<2>());
    }
    const double wx = std::max(hi.x() - lo.x(), 1e-9), wy = std::max(hi.y() - lo.y(), 1e-9);
    const double target_cells = std::max(1.0, static_cast<double>(ids.size()) / 2.0);
    h_ = std::max({std::sqrt(wx * wy / target_cells), std::max(wx, wy) / target_cells, 1e-9});
    gx_ = std::max<long>(1, static_cast<long>(std::ceil(wx / h_)));
    gy_ = std::max<long>(1, static_cast<long>(std::ceil(wy / h_)));
    origin_ = lo;
    cells_.assign(static_cast<std::size_t>(gx_ * gy_), {});
    for (const std::size_t id : ids) {
      const auto [cx, cy] = cell_of(points_[id]);
      cells_[static_cast<std::size_t>(cx * gy_ + cy)].push_back(id);
    }
    built_count_ = alive_count_ = ids.size();
  }

  [[nodiscard]] std::pair<long, long> cell_of(const Vector3& p) const {
    const auto clamp_cell = [](double v, long n) {
      return std::clamp(static_cast<long>(std::floor(v)), 0L, n - 1);
    };
    return {clamp_cell((p.x() - origin_.x()) / h_, gx_),
            clamp_cell((p.y() - origin_.y()) / h_, gy_)};
  }

  std::span<const Vector3> points_;
  std::vector<std::size_t> alive_;
  std::vector<std::vector<std::size_t>> cells_;
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  double h_ = 1.0;
  long gx_ = 1, gy_ = 1;
  std::size_t built_count_ = 0, alive_count_ = 0;
};

// The k nearest other points of every point in `ids` (xy grid of about two points a cell, rings
// searched until the k-th distance is below the ring bound).
std::vector<std::vector<std::size_t>> nearest_neighbours(std::span<const Vector3> p,
                                                         const std::vector<std::size_t>& ids,
                                                         std::size_t k) {
  Eigen::Vector2d lo(kInf, kInf), hi(-kInf, -kInf);
  for (const std::size_t id : ids) {
    lo = lo.cwiseMin(p[id].head<2>());
    hi = hi.cwiseMax(p[id].head<2>());
  }
  const double wx = std::max(hi.x() - lo.x(), 1e-9), wy = std::max(hi.y() - lo.y(), 1e-9);
  const double cells = std::max(1.0, static_cast<double>(ids.size()) / 2.0);
  const double h = std::max({std::sqrt(wx * wy / cells), std::max(wx, wy) / cells, 1e-9});
  const long gx = std::max<long>(1, static_cast<long>(std::ceil(wx / h)));
  const long gy = std::max<long>(1, static_cast<long>(std::ceil(wy / h)));
  const auto cell_of = [&](const Vector3& q) {
    return std::pair{std::clamp(static_cast<long>((q.x() - lo.x()) / h), 0L, gx - 1),
                     std::clamp(static_cast<long>((q.y() - lo.y()) / h), 0L, gy - 1)};
  };
  std::vector<std::vector<std::size_t>> grid(static_cast<std::size_t>(gx * gy));
  for (const std::size_t id : ids) {
    const auto [cx, cy] = cell_of(p[id]);
    grid[static_cast<std::size_t>(cx * gy + cy)].push_back(id);
  }
  std::vector<std::vector<std::size_t>> out(p.size());
  std::vector<std::pair<double, std::size_t>> found;
  const std::size_t want = std::min(k, ids.size() - 1);
  for (const std::size_t id : ids) {
    found.clear();
    const auto [cx, cy] = cell_of(p[id]);
    for (long r = 0; r <= std::max(gx, gy); ++r) {
      for (long ix = cx - r; ix <= cx + r; ++ix) {
        if (ix < 0 || ix >= gx) continue;
        const bool edge_column = ix == cx - r || ix == cx + r;
        for (long iy = cy - r; iy <= cy + r; iy += edge_column ? 1 : std::max<long>(1, 2 * r)) {
          if (iy < 0 || iy >= gy) continue;
          for (const std::size_t other : grid[static_cast<std::size_t>(ix * gy + iy)]) {
            if (other != id) found.emplace_back((p[other] - p[id]).squaredNorm(), other);
          }
        }
      }
      if (found.size() >= want) {
        std::nth_element(found.begin(), found.begin() + static_cast<std::ptrdiff_t>(want - 1),
                         found.end());
        const double bound = static_cast<double>(r) * h;
        if (want == 0 || found[want - 1].first <= bound * bound) break;
      }
    }
    std::sort(found.begin(), found.end());
    for (std::size_t m = 0; m < want && m < found.size(); ++m) out[id].push_back(found[m].second);
  }
  return out;
}

// 2-opt on an open path with an optional fixed start point, Euclidean, over neighbour lists:
// for the edge (a, b) leaving path[i], try every near neighbour c = path[j] of a further on, and
// reverse path[i+1..j] when (a, c) + (b, path[j+1]) is shorter than (a, b) + (c, path[j+1]).
// The edge from the start point is tried against the same lists.
void two_opt(std::span<const Vector3> p, const std::optional<Vector3>& start,
             std::vector<std::size_t>& path, std::size_t neighbours, std::size_t passes) {
  const std::size_t m = path.size();
  if (m < 3 || passes == 0) return;
  const std::vector<std::vector<std::size_t>> near = nearest_neighbours(p, path, neighbours);
  std::vector<std::size_t> at(p.size(), 0);  // position of a node in the path
  for (std::size_t k = 0; k < m; ++k) at[path[k]] = k;
  const auto dist = [&](std::size_t a, std::size_t b) { return (p[a] - p[b]).norm(); };
  for (std::size_t pass = 0; pass < passes; ++pass) {
    bool improved = false;
    for (std::size_t i = 0; i + 1 < m; ++i) {
      const std::size_t a = path[i];
      for (const std::size_t c : near[a]) {
        const std::size_t j = at[c];
        if (j <= i + 1) continue;
        const std::size_t b = path[i + 1];
        const double before = dist(a, b) + (j + 1 < m ? dist(c, path[j + 1]) : 0.0);
        const double after = dist(a, c) + (j + 1 < m ? dist(b, path[j + 1]) : 0.0);
        if (after < before - 1e-12) {
          std::reverse(path.begin() + static_cast<std::ptrdiff_t>(i) + 1,
                       path.begin() + static_cast<std::ptrdiff_t>(j) + 1);
          for (std::size_t k = i + 1; k <= j; ++k) at[path[k]] = k;
          improved = true;
        }
      }
    }
    if (start) {  // a better first node: reverse path[0..j]
      for (std::size_t j = 1; j < m; ++j) {
        const double before =
            (p[path[0]] - *start).norm() + (j + 1 < m ? dist(path[j], path[j + 1]) : 0.0);
        const double after =
            (p[path[j]] - *start).norm() + (j + 1 < m ? dist(path[0], path[j + 1]) : 0.0);
        if (after < before - 1e-12 && j <= neighbours) {
          std::reverse(path.begin(), path.begin() + static_cast<std::ptrdiff_t>(j) + 1);
          for (std::size_t k = 0; k <= j; ++k) at[path[k]] = k;
          improved = true;
        }
      }
    }
    if (!improved) break;
  }
}

}  // namespace

Sequencer::Sequencer(SequencerOptions options) : options_(options) {
  if (!(options.tool_change_cost >= 0.0) || options.exact_limit > 20) {
    throw std::invalid_argument("sequencer: tool_change_cost must be >= 0, exact_limit <= 20");
  }
}

double Sequencer::edge(const SequenceNode& a, const SequenceNode& b) const {
  return (a.tool != b.tool ? options_.tool_change_cost : 0.0) + (a.p_W - b.p_W).norm();
}

double Sequencer::start_cost(const SequenceProblem& problem, const SequenceNode& n) const {
  double c = 0.0;
  if (problem.start_tool && *problem.start_tool != n.tool) {
    c += problem.start_change_weight * options_.tool_change_cost;
  }
  if (problem.start_W) c += (n.p_W - *problem.start_W).norm();
  return c;
}

double Sequencer::end_cost(const SequenceProblem& problem, const SequenceNode& n) const {
  const double change =
      problem.end_tool && *problem.end_tool != n.tool ? options_.tool_change_cost : 0.0;
  if (problem.next.empty()) return change;
  double best = kInf;
  for (const SequenceNode& m : problem.next) {
    best = std::min(best, problem.end_tool ? (n.p_W - m.p_W).norm() : edge(n, m));
  }
  return change + best;
}

double Sequencer::cost(const SequenceProblem& problem, std::span<const std::size_t> order) const {
  if (order.empty()) return 0.0;
  double c = start_cost(problem, problem.nodes[order.front()]);
  for (std::size_t k = 1; k < order.size(); ++k) {
    c += edge(problem.nodes[order[k - 1]], problem.nodes[order[k]]);
  }
  return c + end_cost(problem, problem.nodes[order.back()]);
}

std::size_t Sequencer::tool_changes(const SequenceProblem& problem,
                                    std::span<const std::size_t> order) {
  std::size_t changes = 0;
  std::optional<model::ToolKind> tool = problem.start_tool;
  for (const std::size_t i : order) {
    if (tool && *tool != problem.nodes[i].tool) ++changes;
    tool = problem.nodes[i].tool;
  }
  return changes;
}

std::vector<std::size_t> Sequencer::order(const SequenceProblem& problem) const {
  return problem.nodes.size() <= options_.exact_limit ? order_exact(problem)
                                                      : order_heuristic(problem);
}

std::vector<std::size_t> Sequencer::order_exact(const SequenceProblem& problem) const {
  const std::size_t n = problem.nodes.size();
  if (n == 0) return {};
  if (n > 20) throw std::invalid_argument("Held-Karp beyond 20 nodes");
  const std::size_t full = (std::size_t{1} << n) - 1;
  // dp[mask * n + last]: cheapest path visiting `mask`, ending at `last`.
  std::vector<double> dp((full + 1) * n, kInf);
  std::vector<std::uint8_t> parent((full + 1) * n, 0);
  std::vector<double> w(n * n);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) w[i * n + j] = edge(problem.nodes[i], problem.nodes[j]);
    dp[(std::size_t{1} << i) * n + i] = start_cost(problem, problem.nodes[i]);
  }
  for (std::size_t mask = 1; mask <= full; ++mask) {
    for (std::size_t last = 0; last < n; ++last) {
      const double here = dp[mask * n + last];
      if (!(mask >> last & 1U) || here == kInf) continue;
      for (std::size_t j = 0; j < n; ++j) {
        if (mask >> j & 1U) continue;
        const std::size_t next = mask | (std::size_t{1} << j);
        const double c = here + w[last * n + j];
        if (c < dp[next * n + j]) {
          dp[next * n + j] = c;
          parent[next * n + j] = static_cast<std::uint8_t>(last);
        }
      }
    }
  }
  std::size_t last = 0;
  double best = kInf;
  for (std::size_t i = 0; i < n; ++i) {
    const double c = dp[full * n + i] + end_cost(problem, problem.nodes[i]);
    if (c < best) best = c, last = i;
  }
  std::vector<std::size_t> order(n);
  std::size_t mask = full;
  for (std::size_t k = n; k-- > 0;) {
    order[k] = last;
    const std::size_t prev = parent[mask * n + last];
    mask &= ~(std::size_t{1} << last);
    last = prev;
  }
  return order;
}

std::vector<std::size_t> Sequencer::order_heuristic(const SequenceProblem& problem) const {
  const std::size_t n = problem.nodes.size();
  std::vector<model::ToolKind> tools;
  for (const SequenceNode& node : problem.nodes) {
    if (std::find(tools.begin(), tools.end(), node.tool) == tools.end()) tools.push_back(node.tool);
  }
  std::sort(tools.begin(), tools.end());
  // The tool-group order with the fewest changes, counting the start and the way into `next`.
  const auto next_uses = [&](model::ToolKind t) {
    return std::any_of(problem.next.begin(), problem.next.end(),
                       [&](const SequenceNode& m) { return m.tool == t; });
  };
  std::vector<model::ToolKind> best_tools = tools;
  double best_changes = kInf;
  do {
    double changes = static_cast<double>(tools.size() - 1);
    if (problem.start_tool && *problem.start_tool != tools.front()) {
      changes += problem.start_change_weight;
    }
    if (problem.end_tool ? *problem.end_tool != tools.back()
                         : !problem.next.empty() && !next_uses(tools.back())) {
      ++changes;
    }
    if (changes < best_changes) best_changes = changes, best_tools = tools;
  } while (std::next_permutation(tools.begin(), tools.end()));

  std::vector<Vector3> points(n);
  for (std::size_t i = 0; i < n; ++i) points[i] = problem.nodes[i].p_W;
  std::vector<std::size_t> order;
  order.reserve(n);
  std::optional<Vector3> at = problem.start_W;
  for (const model::ToolKind tool : best_tools) {
    std::vector<std::size_t> ids;
    for (std::size_t i = 0; i < n; ++i) {
      if (problem.nodes[i].tool == tool) ids.push_back(i);
    }
    NearestGrid grid(points, ids);
    std::vector<std::size_t> path;
    path.reserve(ids.size());
    // Without a start point, begin at the group's lowest-x corner: one end of its extent.
    Vector3 q = at.value_or(points[*std::min_element(ids.begin(), ids.end(), [&](auto a, auto b) {
      return points[a].x() + points[a].y() < points[b].x() + points[b].y();
    })]);
    while (grid.remaining() > 0) {
      path.push_back(grid.pop_nearest(q));
      q = points[path.back()];
    }
    two_opt(points, at, path, options_.two_opt_neighbours, options_.two_opt_passes);
    order.insert(order.end(), path.begin(), path.end());
    at = points[order.back()];
  }
  return order;
}

}  // namespace maintbot::planning
