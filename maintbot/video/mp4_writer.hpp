// MP4 files from rendered frames (issue 22), encoded with FFmpeg's libavcodec from Debian: H.264
// through libx264 where the library has it (what browsers and players take), else MPEG-4 part 2.
// A module of its own, linked only into the command-line tool: Debian builds FFmpeg with GPL
// parts (libx264), which maintbot's libraries do not link (README, "Licences").
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>

#include "maintbot/sim/video_renderer.hpp"

namespace maintbot::video {

class Mp4Writer final : public sim::FrameSink {
 public:
  // Opens `path` for width × height frames at `fps`; throws InputError naming the file when it
  // cannot be written, std::runtime_error when no encoder can be opened.
  Mp4Writer(const std::filesystem::path& path, int width, int height, double fps);
  ~Mp4Writer() override;
  Mp4Writer(const Mp4Writer&) = delete;
  Mp4Writer& operator=(const Mp4Writer&) = delete;

  void write(std::span<const std::uint8_t> rgb, int width, int height) override;
  // Flushes the encoder and writes the file's index; the destructor does it when not called.
  void finish();

  [[nodiscard]] const std::string& codec() const { return codec_; }
  [[nodiscard]] std::int64_t frames() const { return frames_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string codec_;
  std::int64_t frames_ = 0;
};

}  // namespace maintbot::video
