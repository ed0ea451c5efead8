// The uniformly sampled unit sphere S of the paper's section IV-A and direction sets on it. A
// disassembly space W_D is a set of sample indices; eq. (1) intersects such sets by sorting and
// comparing indices, O(n log n) for n samples.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "maintbot/core/pose.hpp"

namespace maintbot::planning {

// Sorted, duplicate-free indices into a SphereSamples.
using DirectionSet = std::vector<std::uint32_t>;

// Default lattice size (DESIGN.md, "Meanings we fix").
inline constexpr std::size_t kDefaultSamples = 4096;

class SphereSamples {
 public:
  // A Fibonacci lattice of `lattice_size` near-uniform unit directions, followed by the `extra`
  // directions (normalized, sorted, equal ones to 1e-9 per coordinate kept once). A lattice
  // almost never holds an exact contact axis or plane normal, so callers add those as extras.
  // Throws std::invalid_argument for lattice_size == 0 or a zero/non-finite extra.
  explicit SphereSamples(std::size_t lattice_size = kDefaultSamples,
                         std::span<const Vector3> extra = {});

  [[nodiscard]] std::size_t size() const { return x_.size(); }
  [[nodiscard]] std::size_t lattice_size() const { return lattice_size_; }
  [[nodiscard]] Vector3 direction(std::size_t i) const { return {x_[i], y_[i], z_[i]}; }
  // Structure-of-arrays coordinates, for vectorizable scans.
  [[nodiscard]] const std::vector<double>& x() const { return x_; }
  [[nodiscard]] const std::vector<double>& y() const { return y_; }
  [[nodiscard]] const std::vector<double>& z() const { return z_; }
  // Mean angular spacing of the lattice, sqrt(4π / n) (rad).
  [[nodiscard]] double spacing() const;
  // Index of the extra direction equal to `d` (within about 1e-6 rad), or size() if none.
  [[nodiscard]] std::size_t find_extra(const Vector3& d) const;

 private:
  void add(const Vector3& d);

  std::size_t lattice_size_ = 0;
  std::vector<double> x_, y_, z_;
};

// Every index of `samples`: the initial disassembly space W_D (nothing blocks yet).
[[nodiscard]] DirectionSet all_directions(const SphereSamples& samples);

// {i : d_i · m > threshold}: `out` is overwritten and returned sorted (scan order = index order).
void half_space(const SphereSamples& samples, const Vector3& m, double threshold,
                DirectionSet& out);

// {i : |d_i · a| >= threshold}: both ends of an axis.
void double_cone(const SphereSamples& samples, const Vector3& a, double threshold,
                 DirectionSet& out);

// eq. (1) for two sets: the indices in both, by comparing the sorted lists (linear merge, or a
// galloping search when one list is much shorter). Commutative and idempotent.
[[nodiscard]] DirectionSet intersect(const DirectionSet& a, const DirectionSet& b);
// The same into `out` (which must not alias a or b), reusing its storage.
void intersect_into(const DirectionSet& a, const DirectionSet& b, DirectionSet& out);

}  // namespace maintbot::planning
