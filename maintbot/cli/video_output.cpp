#include "maintbot/cli/video_output.hpp"

#include <fmt/format.h>

#include <charconv>

#include "maintbot/core/error.hpp"
#include "maintbot/experiments/shard.hpp"
#include "maintbot/experiments/trial_replay.hpp"
#include "maintbot/sim/video_renderer.hpp"
#include "maintbot/video/mp4_writer.hpp"

namespace maintbot::cli {
namespace {

// The N of --video-trials N, or -1 for failed / all.
int first_n(const std::string& trials) {
  int n = -1;
  const auto [end, ec] = std::from_chars(trials.data(), trials.data() + trials.size(), n);
  return ec == std::errc{} && end == trials.data() + trials.size() ? n : -1;
}

}  // namespace

void check_video_request(const VideoRequest& request) {
  if (request.dir.empty()) return;
  if (request.trials != "failed" && request.trials != "all" && first_n(request.trials) < 1) {
    throw InputError({}, fmt::format("--video-trials '{}': expected failed, all or a number of "
                                     "trials (at least 1)",
                                     request.trials));
  }
  if (!(request.speed > 0.0) || request.speed > 1000.0) {
    throw InputError({}, fmt::format("--video-speed {}: expected a speed-up above 0 and at most "
                                     "1000",
                                     request.speed));
  }
  std::error_code ec;
  std::filesystem::create_directories(request.dir, ec);
  if (ec) {
    throw InputError({request.dir, 0, 0}, "cannot create the video folder: " + ec.message());
  }
}

bool wants_video(const VideoRequest& request, const experiments::TrialRecord& trial) {
  if (request.dir.empty() || !trial.replay) return false;
  if (request.trials == "all") return true;
  if (request.trials == "failed") return !trial.success;
  return trial.index < first_n(request.trials);
}

std::string video_caption(const experiments::TrialReplay& replay, const std::string& trial,
                          double t) {
  const experiments::TimelineEntry* now = nullptr;
  for (const experiments::TimelineEntry& e : replay.timeline) {
    if (e.t_start <= t) now = &e;
  }
  std::string text = fmt::format("{}  {:6.1f} s", trial, t);
  if (now != nullptr) {
    text += fmt::format("  {}  {} {}  {}  {} {}", now->stage, now->primitive, now->component,
                        now->tool.empty() ? "/" : now->tool, now->mode, now->axes);
  }
  return text;
}

std::filesystem::path write_trial_video(const VideoRequest& request,
                                        const experiments::TrialGroup& group,
                                        const experiments::TrialRecord& trial) {
  const std::filesystem::path file = std::filesystem::path(request.dir) /
                                     (experiments::trial_file_stem(group, trial.index) + ".mp4");
  sim::VideoOptions options;
  options.speed = request.speed;
  video::Mp4Writer writer(file, options.width, options.height, options.fps);
  const std::string name = experiments::trial_name(group, trial.index);
  (void)sim::render_video(
      trial.replay->recording, options,
      [&](double t) { return video_caption(*trial.replay, name, t); }, writer);
  writer.finish();
  return file;
}

}  // namespace maintbot::cli
