// The MP4 writer (issue 22): what it writes, read back by FFmpeg's own ffprobe and ffmpeg.
#include "maintbot/video/mp4_writer.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "maintbot/core/error.hpp"

namespace maintbot::video {
namespace {

namespace fs = std::filesystem;

std::string probe(const fs::path& file) {
  const fs::path out = fs::path(file).concat(".probe");
  const std::string command =
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=codec_name,width,height,nb_read_frames,avg_frame_rate -of default=nw=1 " +
      file.string() + " > " + out.string() + " 2>&1";
  if (std::system(command.c_str()) != 0) return "ffprobe failed";
  std::ifstream in(out);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(Mp4Writer, FramesWrittenAreTheFramesFfprobeCounts) {
  if (std::system("command -v ffprobe > /dev/null 2>&1") != 0) {
    GTEST_SKIP() << "ffprobe is not installed (scripts/install-deps installs ffmpeg)";
  }
  const fs::path file = fs::temp_directory_path() / "maintbot_mp4_writer_test.mp4";
  constexpr int kWidth = 320;
  constexpr int kHeight = 180;
  for (const int frames : {1, 45}) {
    fs::remove(file);
    Mp4Writer writer(file, kWidth, kHeight, 30.0);
    std::vector<std::uint8_t> rgb(3 * kWidth * kHeight);
    for (int f = 0; f < frames; ++f) {
      // A bar moving across a gradient: frames that differ, as a video's do.
      for (int y = 0; y < kHeight; ++y) {
        for (int x = 0; x < kWidth; ++x) {
          std::uint8_t* p = &rgb[3 * (y * kWidth + x)];
          const bool bar = std::abs(x - 7 * f % kWidth) < 8;
          p[0] = bar ? 255 : static_cast<std::uint8_t>(x * 255 / kWidth);
          p[1] = static_cast<std::uint8_t>(y * 255 / kHeight);
          p[2] = bar ? 0 : 128;
        }
      }
      writer.write(rgb, kWidth, kHeight);
    }
    writer.finish();
    EXPECT_EQ(writer.frames(), frames);
    const std::string info = probe(file);
    EXPECT_THAT(info, ::testing::HasSubstr("nb_read_frames=" + std::to_string(frames))) << info;
    EXPECT_THAT(info, ::testing::HasSubstr("width=320"));
    EXPECT_THAT(info, ::testing::HasSubstr("avg_frame_rate=30/1"));
    EXPECT_THAT(info,
                ::testing::HasSubstr("codec_name=" +
                                     std::string(writer.codec() == "libx264" ? "h264" : "mpeg4")));
  }
  // A frame of another size is refused, not scaled silently.
  Mp4Writer writer(file, kWidth, kHeight, 30.0);
  std::vector<std::uint8_t> small(3 * 16 * 16);
  EXPECT_THROW(writer.write(small, 16, 16), std::invalid_argument);
  fs::remove(file);
}

TEST(Mp4Writer, AFolderThatCannotBeWrittenIsNamed) {
  const fs::path file = "/nonexistent-folder/maintbot/clip.mp4";
  try {
    Mp4Writer writer(file, 64, 64, 30.0);
    FAIL() << "a video was opened in a folder that does not exist";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr(file.string()));
  }
}

}  // namespace
}  // namespace maintbot::video
