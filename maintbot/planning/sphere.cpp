#include "maintbot/planning/sphere.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace maintbot::planning {
namespace {

// find_extra: closer than this (cosine) is the same direction.
constexpr double kSameDirectionCos = 1.0 - 1e-12;

// Exponential then binary search for the first element >= value in [first, last).
const std::uint32_t* gallop(const std::uint32_t* first, const std::uint32_t* last,
                            std::uint32_t value) {
  std::size_t step = 1;
  const std::uint32_t* lo = first;
  while (first + step < last && first[step] < value) {
    lo = first + step;
    step *= 2;
  }
  return std::lower_bound(lo, std::min(first + step + 1, last), value);
}

}  // namespace

SphereSamples::SphereSamples(std::size_t lattice_size, std::span<const Vector3> extra)
    : lattice_size_(lattice_size) {
  if (lattice_size == 0) throw std::invalid_argument("a sphere needs at least one sample");
  const std::size_t total = lattice_size + extra.size();
  x_.reserve(total);
  y_.reserve(total);
  z_.reserve(total);
  // Fibonacci lattice: equal-area bands in z, longitude advanced by the golden angle.
  const double golden_angle = std::numbers::pi * (3.0 - std::sqrt(5.0));
  const double n = static_cast<double>(lattice_size);
  for (std::size_t i = 0; i < lattice_size; ++i) {
    const double z = 1.0 - (2.0 * static_cast<double>(i) + 1.0) / n;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = golden_angle * static_cast<double>(i);
    x_.push_back(r * std::cos(phi));
    y_.push_back(r * std::sin(phi));
    z_.push_back(z);
  }
  // Extras are deduplicated by sorting them on their coordinates rounded to 1e-9 (O(m log m);
  // directions an assembly shares, like a stack of +z normals, become one sample).
  std::vector<std::pair<std::array<long long, 3>, Vector3>> keyed;
  keyed.reserve(extra.size());
  for (const Vector3& d : extra) {
    if (!d.allFinite() || d.norm() < 1e-12) {
      throw std::invalid_argument("an extra sphere direction must be finite and non-zero");
    }
    const Vector3 u = d.normalized();
    keyed.push_back(
        {{std::llround(u.x() * 1e9), std::llround(u.y() * 1e9), std::llround(u.z() * 1e9)}, u});
  }
  std::stable_sort(keyed.begin(), keyed.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (std::size_t i = 0; i < keyed.size(); ++i) {
    if (i == 0 || keyed[i].first != keyed[i - 1].first) add(keyed[i].second);
  }
}

void SphereSamples::add(const Vector3& d) {
  x_.push_back(d.x());
  y_.push_back(d.y());
  z_.push_back(d.z());
}

double SphereSamples::spacing() const {
  return std::sqrt(4.0 * std::numbers::pi / static_cast<double>(lattice_size_));
}

std::size_t SphereSamples::find_extra(const Vector3& d) const {
  for (std::size_t i = lattice_size_; i < size(); ++i) {
    if (x_[i] * d.x() + y_[i] * d.y() + z_[i] * d.z() >= kSameDirectionCos) return i;
  }
  return size();
}

DirectionSet all_directions(const SphereSamples& samples) {
  DirectionSet all(samples.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<std::uint32_t>(i);
  return all;
}

namespace {

// The samples whose dot product with `m` passes `keep`, in index order. Branch-free compaction:
// about half the samples pass a half-space test, so a branch would mispredict often.
template <typename Keep>
void select_by_dot(const SphereSamples& samples, const Vector3& m, DirectionSet& out, Keep keep) {
  const std::size_t n = samples.size();
  out.resize(n);
  const double* x = samples.x().data();
  const double* y = samples.y().data();
  const double* z = samples.z().data();
  const double mx = m.x(), my = m.y(), mz = m.z();
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {
    out[k] = static_cast<std::uint32_t>(i);
    k += static_cast<std::size_t>(keep(x[i] * mx + y[i] * my + z[i] * mz));
  }
  out.resize(k);
}

}  // namespace

void half_space(const SphereSamples& samples, const Vector3& m, double threshold,
                DirectionSet& out) {
  select_by_dot(samples, m, out, [threshold](double d) { return d > threshold; });
}

void double_cone(const SphereSamples& samples, const Vector3& a, double threshold,
                 DirectionSet& out) {
  select_by_dot(samples, a, out, [threshold](double d) { return std::abs(d) >= threshold; });
}

void intersect_into(const DirectionSet& a, const DirectionSet& b, DirectionSet& out) {
  const DirectionSet& small = a.size() <= b.size() ? a : b;
  const DirectionSet& large = a.size() <= b.size() ? b : a;
  out.resize(small.size());
  std::size_t k = 0;
  if (small.size() * 16 < large.size()) {
    const std::uint32_t* pos = large.data();
    const std::uint32_t* end = large.data() + large.size();
    for (const std::uint32_t v : small) {
      pos = gallop(pos, end, v);
      if (pos == end) break;
      if (*pos == v) out[k++] = v;
    }
  } else {
    std::size_t i = 0, j = 0;
    while (i < small.size() && j < large.size()) {
      const std::uint32_t u = small[i], v = large[j];
      out[k] = u;
      k += static_cast<std::size_t>(u == v);
      i += static_cast<std::size_t>(u <= v);
      j += static_cast<std::size_t>(v <= u);
    }
  }
  out.resize(k);
}

DirectionSet intersect(const DirectionSet& a, const DirectionSet& b) {
  DirectionSet out;
  intersect_into(a, b, out);
  return out;
}

}  // namespace maintbot::planning
