// The replay file's frames (issue 22): what the encoder writes decodes back to every moving
// body's pose within its quantum, a body at rest is left out of the frames, and a quaternion that
// flips sign between frames (q and -q are one rotation) stays one small step.
#include "maintbot/report/replay.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace maintbot::report {
namespace {

experiments::TrialReplay synthetic_replay(std::uint64_t seed, std::size_t frames) {
  experiments::TrialReplay replay;
  sim::Recording& r = replay.recording;
  r.bodies = {{"world", sim::BodyKind::kCell, {}},
              {"peg", sim::BodyKind::kComponent, {}},
              {"link1", sim::BodyKind::kArm, {}}};
  sim::RecordedGeom box;
  box.size = {0.1, 0.2, 0.3};
  r.bodies[1].geoms.push_back(box);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> step(0.0, 0.002);
  Vector3 p(0.4, -0.1, 0.05);
  for (std::size_t f = 0; f < frames; ++f) {
    r.t.push_back(static_cast<double>(f) / 30.0);
    r.poses.push_back({0, 0, 0, 1, 0, 0, 0});  // the world, at rest
    p += Vector3(step(rng), step(rng), step(rng));
    r.poses.push_back({p.x(), p.y(), p.z(), 1, 0, 0, 0});
    // A turn about z; every other frame the recorder hands over -q.
    const double a = 0.01 * static_cast<double>(f);
    const double sign = f % 2 == 0 ? 1.0 : -1.0;
    r.poses.push_back({0, 0, 0.11, sign * std::cos(a / 2), 0, 0, sign * std::sin(a / 2)});
  }
  replay.timeline.push_back({0.0, 1.0, "disassembly", "roughPos", "peg", "", "path",
                             "(pos pos pos pos pos pos)", "success"});
  return replay;
}

TEST(Replay, FramesDecodeToThePosesWithinTheirQuantum) {
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    const experiments::TrialReplay replay = synthetic_replay(seed, 300);
    experiments::TrialRecord record;
    record.success = true;
    const nlohmann::json document = replay_json(replay, record, "peg_in_hole.none.0", "peg#0");
    const DecodedFrames decoded = decode_frames(document);
    ASSERT_EQ(decoded.t.size(), 300u);
    ASSERT_EQ(decoded.moving, (std::vector<int>{1, 2}));  // the world does not move
    const sim::Recording& r = replay.recording;
    for (std::size_t f = 0; f < 300; ++f) {
      EXPECT_NEAR(decoded.t[f], r.t[f], kTimeQuantum);
      for (std::size_t m = 0; m < 2; ++m) {
        const sim::BodyPose& want = r.pose(f, m + 1);
        const double* got = &decoded.poses[f][7 * m];
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(got[k], want[k], kPositionQuantum);
        // The same rotation: q or -q, each component within half a quantum.
        double dot = 0.0;
        for (int k = 3; k < 7; ++k) dot += got[k] * want[k];
        const double sign = dot < 0.0 ? -1.0 : 1.0;
        for (int k = 3; k < 7; ++k) {
          EXPECT_NEAR(got[k], sign * want[k], 0.5 * kQuaternionQuantum + 1e-12) << "frame " << f;
        }
      }
    }
    EXPECT_EQ(document["bodies"][1]["geoms"][0]["shape"], "box");
    EXPECT_EQ(document["timeline"][0]["primitive"], "roughPos");
  }
}

TEST(Replay, ABodyAtRestCostsAlmostNothing) {
  // 3000 frames (100 s): the moving bodies' data, not the frames', sets the size.
  experiments::TrialReplay replay = synthetic_replay(4, 3000);
  experiments::TrialRecord record;
  const std::size_t with_motion =
      replay_json(replay, record, "k", "t")["frames"]["data"].get<std::string>().size();
  for (std::size_t f = 0; f < 3000; ++f) {
    replay.recording.poses[3 * f + 1] = replay.recording.poses[1];  // the peg stays put
    replay.recording.poses[3 * f + 2] = replay.recording.poses[2];
  }
  const nlohmann::json still = replay_json(replay, record, "k", "t");
  EXPECT_TRUE(still["frames"]["moving"].empty());
  // Only the clock ticks: one two-byte delta per frame (1/30 s in 0.1 ms), 4/3 of it in base64.
  EXPECT_LE(still["frames"]["data"].get<std::string>().size(), 8000u + 4u);
  EXPECT_GT(with_motion, 5u * still["frames"]["data"].get<std::string>().size());
}

}  // namespace
}  // namespace maintbot::report
