// `maintbot run --video` (issue 22): a 720p MP4 per chosen trial, rendered from its recording,
// with as many frames as the trial's recorded span asks at the requested speed (ffprobe counts
// them); bad video options are bad input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "maintbot/cli/commands.hpp"
#include "maintbot/cli/test/cli_test_support.hpp"
#include "maintbot/report/replay.hpp"

namespace maintbot::cli {
namespace {

namespace fs = std::filesystem;

using test::read_text;

TEST(VideoCli, AChosenTrialGetsA720pClipWithAFrameEveryStepOfItsRecording) {
  if (!test::on_path("ffprobe")) {
    GTEST_SKIP() << "ffprobe is not installed (scripts/install-deps installs ffmpeg)";
  }
  const fs::path root =
      fs::temp_directory_path() / ("maintbot_video_cli_test." + std::to_string(::getpid()));
  fs::remove_all(root);
  // 35 s of peg in hole at 5× is a 7 s clip (tests render 10 s at most).
  const test::Result run = test::run(
      {"run", "peg_in_hole", "--trials", "1", "--perception", "noise_model", "--path-planner",
       "straight", "--out", (root / "out").string(), "--video", (root / "video").string(),
       "--video-trials", "all", "--video-speed", "5", "--progress", "none"});
  ASSERT_LE(run.code, kTaskFailed) << run.err;
  const fs::path clip = root / "video" / "peg_in_hole.none.0.mp4";
  ASSERT_TRUE(fs::exists(clip)) << run.err;
  // The recording's span, from the replay written beside the report.
  const std::string text = read_text(root / "out" / "replay" / "peg_in_hole.none.0.js");
  const auto at = text.find("] = ") + 4;
  const report::DecodedFrames frames =
      report::decode_frames(nlohmann::json::parse(text.substr(at, text.rfind(';') - at)));
  ASSERT_GT(frames.t.size(), 100u);
  const double step = 5.0 / 30.0;
  const int expected =
      static_cast<int>(std::floor((frames.t.back() - frames.t.front()) / step + 1e-6)) + 1;
  const fs::path probe = root / "probe.txt";
  ASSERT_EQ(std::system(("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                         "stream=width,height,nb_read_frames,avg_frame_rate -of default=nw=1 " +
                         clip.string() + " > " + probe.string())
                            .c_str()),
            0);
  const std::string info = read_text(probe);
  EXPECT_THAT(info, ::testing::HasSubstr("width=1280"));
  EXPECT_THAT(info, ::testing::HasSubstr("height=720"));
  EXPECT_THAT(info, ::testing::HasSubstr("avg_frame_rate=30/1"));
  EXPECT_THAT(info, ::testing::HasSubstr("nb_read_frames=" + std::to_string(expected))) << info;
  if (!::testing::Test::HasFailure()) fs::remove_all(root);
}

TEST(VideoCli, BadVideoOptionsAreBadInput) {
  const test::Result trials =
      test::run({"run", "peg_in_hole", "--video", "/tmp/maintbot_v", "--video-trials", "some"});
  EXPECT_EQ(trials.code, kBadInput);
  EXPECT_THAT(trials.err, ::testing::HasSubstr("--video-trials 'some'"));
  const test::Result speed =
      test::run({"run", "peg_in_hole", "--video", "/tmp/maintbot_v", "--video-speed", "0"});
  EXPECT_EQ(speed.code, kBadInput);
  EXPECT_THAT(speed.err, ::testing::HasSubstr("--video-speed"));
}

}  // namespace
}  // namespace maintbot::cli
