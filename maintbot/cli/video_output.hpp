// `maintbot run --video DIR [--video-trials failed|all|N] [--video-speed X]` (issue 22): an MP4
// of each chosen trial, rendered from its recording once the trial has ended.
#pragma once

#include <filesystem>
#include <string>

#include "maintbot/experiments/campaign_result.hpp"

namespace maintbot::cli {

struct VideoRequest {
  std::string dir;                // empty: no videos
  std::string trials = "failed";  // failed | all | N (the first N trials of every group)
  double speed = 1.0;             // simulated seconds per second of video
};

// Checks the request before anything runs; throws InputError saying what is wrong.
void check_video_request(const VideoRequest& request);

// Whether the request wants a video of this trial (one that has a recording).
[[nodiscard]] bool wants_video(const VideoRequest& request, const experiments::TrialRecord& trial);

// Renders DIR/<scenario>.<fault>.<index>.mp4 (720p, 30 fps, a caption naming the primitive) and
// returns its path.
std::filesystem::path write_trial_video(const VideoRequest& request,
                                        const experiments::TrialGroup& group,
                                        const experiments::TrialRecord& trial);

// The caption at robot time t: the trial, the time, and the primitive running then with its
// component, tool and control modes.
[[nodiscard]] std::string video_caption(const experiments::TrialReplay& replay,
                                        const std::string& trial, double t);

}  // namespace maintbot::cli
