// Video of a recorded trial (issue 22): the recording's cell compiled again, set to each frame's
// recorded position state (MuJoCo's own kinematics, so every body is where it was), rendered
// offscreen through EGL with MuJoCo's renderer from a camera looking at the work piece, a caption
// line on top. The frames go to a FrameSink (the video module encodes them), so that the encoder's
// libraries stay out of sim.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>

#include "maintbot/sim/recording.hpp"

namespace maintbot::sim {

class FrameSink {
 public:
  virtual ~FrameSink() = default;
  // One frame, rgb row-major from the top-left pixel, 3 bytes a pixel.
  virtual void write(std::span<const std::uint8_t> rgb, int width, int height) = 0;
};

struct VideoOptions {
  int width = 1280;  // 720p
  int height = 720;
  double fps = 30.0;
  double speed = 1.0;  // simulated seconds per second of video
};

// Renders the recording into `sink`: a frame every speed / fps seconds of simulated time, from the
// first recorded frame to the last, each with caption(t) (robot time) drawn at the top left.
// Returns the number of frames written. Throws ScenarioError for a recording without its cell or
// frames, RenderError when no EGL context can be had.
int render_video(const Recording& recording, const VideoOptions& options,
                 const std::function<std::string(double t)>& caption, FrameSink& sink);

}  // namespace maintbot::sim
