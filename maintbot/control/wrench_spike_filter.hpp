// A per-axis median of the last three wrench samples: a single-sample outlier (an F/T spike from
// electrical noise or a cable knock) never reaches the force laws or the contact-force stop,
// while a real contact passes with one sample of delay (1 ms at the cell's 1 kHz sampling).
// Allocation-free; counts the samples it rejected as spikes.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "maintbot/core/pose.hpp"

namespace maintbot::control {

class WrenchSpikeFilter {
 public:
  // A sample whose force differs from the median by more than this counts as a spike (N).
  explicit WrenchSpikeFilter(double spike_threshold_n = 20.0) noexcept
      : threshold_(spike_threshold_n) {}

  // Forgets the samples (the statistics stay).
  void reset() noexcept {
    count_ = 0;
    last_time_ = -1.0;
  }

  // A new sample taken at `t`; a sample already given for the same time is ignored.
  void add(double t, const Wrench& F) noexcept {
    if (count_ > 0 && t == last_time_) return;
    last_time_ = t;
    samples_[next_] = F;
    next_ = (next_ + 1) % 3;
    if (count_ < 3) ++count_;
    if (count_ < 3) {
      median_ = F;
      return;
    }
    for (int i = 0; i < 6; ++i) {
      const double a = samples_[0][i], b = samples_[1][i], c = samples_[2][i];
      median_[i] = std::max(std::min(a, b), std::min(std::max(a, b), c));
    }
    // The newest sample against the median: an outlier the median kept out.
    if ((F.head<3>() - median_.head<3>()).norm() > threshold_) {
      ++spikes_;
      if (first_spike_t_ < 0.0) first_spike_t_ = t;
    }
  }

  [[nodiscard]] const Wrench& value() const noexcept { return median_; }
  [[nodiscard]] double last_time() const noexcept { return count_ > 0 ? last_time_ : -1.0; }
  [[nodiscard]] std::int64_t spikes() const noexcept { return spikes_; }
  [[nodiscard]] double first_spike_t() const noexcept { return first_spike_t_; }

 private:
  double threshold_;
  std::array<Wrench, 3> samples_{Wrench::Zero(), Wrench::Zero(), Wrench::Zero()};
  int next_ = 0;
  int count_ = 0;
  double last_time_ = -1.0;
  Wrench median_ = Wrench::Zero();
  std::int64_t spikes_ = 0;
  double first_spike_t_ = -1.0;
};

}  // namespace maintbot::control
