// Samples a running simulation into a Recording (recording.hpp) at a fixed rate of simulated
// time: called after every physics step, it copies the poses of the bodies that carry visual
// geometry once a frame is due. Sim-private (it reads mjModel and mjData).
#pragma once

#include "maintbot/sim/detail/mujoco_support.hpp"
#include "maintbot/sim/recording.hpp"

namespace maintbot::sim {

class ReplayRecorder {
 public:
  // The bodies and their visual geoms (groups 0 to 2, not fully transparent) of `m`.
  ReplayRecorder(const mjModel* m, double rate_hz);

  // Records a frame when one is due at d->time (the first call always records).
  void sample(const mjModel* m, const mjData* d);

  // What was recorded so far; the recorder starts again empty of frames.
  [[nodiscard]] Recording take();

 private:
  Recording recording_;
  std::vector<int> body_ids_;  // MuJoCo body id of each recorded body
  double next_t_ = -1.0;
};

}  // namespace maintbot::sim
