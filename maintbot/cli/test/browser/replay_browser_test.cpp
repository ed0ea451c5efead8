// Issue 22 in a real browser: report.html opened from file:// in headless Chromium (WebGL2
// through SwiftShader), its viewer loading a trial's replay with <script src>. Judged from the
// screenshots' pixels: the viewer draws the cell (not a blank canvas); with only the components
// drawn, the peg stored mid-trial changes the picture, and scrubbing to the end shows it back in
// place: the same pixels as at the start, as the trial's final-state check says (within 2 mm).
// ctest runs it alone (RESOURCE_LOCK chromium): Chromium takes both cores while it starts.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "maintbot/cli/commands.hpp"
#include "maintbot/cli/test/cli_test_support.hpp"

namespace maintbot::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr int kWidth = 960;
constexpr int kHeight = 540;

using test::on_path;

using test::read_text;

// A screenshot of `url` as RGB bytes (kWidth × kHeight × 3), empty when Chromium or the PNG
// decoder failed; what they printed goes to `log`.
std::vector<std::uint8_t> screenshot(const std::string& url, const fs::path& dir,
                                     const std::string& name, std::string& log) {
  const fs::path png = dir / (name + ".png");
  const fs::path rgb = dir / (name + ".rgb");
  const fs::path output = dir / (name + ".log");
  // The flags of a headless Chromium as root on a machine without a network or a GPU.
  const std::string chromium =
      "timeout 120 chromium --headless --no-sandbox --enable-unsafe-swiftshader --no-first-run "
      "--disable-background-networking --disable-component-update --disable-sync "
      "--user-data-dir=" +
      (dir / ("profile-" + name)).string() + " --window-size=" + std::to_string(kWidth) + "," +
      std::to_string(kHeight) + " --virtual-time-budget=10000 --screenshot=" + png.string() + " '" +
      url + "' > " + output.string() + " 2>&1";
  const std::string decode = "ffmpeg -loglevel error -y -i " + png.string() +
                             " -f rawvideo -pix_fmt rgb24 " + rgb.string() + " >> " +
                             output.string() + " 2>&1";
  if (std::system(chromium.c_str()) != 0 || std::system(decode.c_str()) != 0) {
    log += read_text(output);
    return {};
  }
  const std::string bytes = read_text(rgb);
  return {bytes.begin(), bytes.end()};
}

// Pixels that differ by more than 40 of 255 in some channel.
int changed_pixels(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  int n = 0;
  for (std::size_t i = 0; i + 2 < a.size() && i + 2 < b.size(); i += 3) {
    for (std::size_t c = 0; c < 3; ++c) {
      if (std::abs(int{a[i + c]} - int{b[i + c]}) > 40) {
        ++n;
        break;
      }
    }
  }
  return n;
}

TEST(ReplayBrowser, TheViewerDrawsTheCellAndTheEndShowsThePartsBackInPlace) {
  if (!on_path("chromium") || !on_path("ffmpeg")) {
    GTEST_SKIP() << "Chromium or FFmpeg is not installed (scripts/install-deps installs the "
                    "Debian packages chromium and ffmpeg)";
  }
  const fs::path root = fs::temp_directory_path() / "maintbot_replay_browser_test";
  fs::remove_all(root);
  const fs::path out = root / "out";
  const test::Result run = test::run({"run", "peg_in_hole", "--trials", "1", "--seed", "1",
                                      "--perception", "noise_model", "--path-planner", "straight",
                                      "--out", out.string(), "--progress", "none"});
  ASSERT_EQ(run.code, kSuccess) << run.err;
  const fs::path script = out / "replay" / "peg_in_hole.none.0.js";
  ASSERT_TRUE(fs::exists(script));
  ASSERT_TRUE(fs::exists(out / "viewer.js"));
  EXPECT_THAT(read_text(out / "report.html"),
              ::testing::HasSubstr("href=\"#replay=peg_in_hole.none.0\""));
  // When the peg lies in storage: the end of the disassembly.
  const std::string text = read_text(script);
  const json replay =
      json::parse(text.substr(text.find("] = ") + 4, text.rfind(';') - text.find("] = ") - 4));
  double t_stored = -1.0;
  for (const json& e : replay["timeline"]) {
    if (e["stage"] == "disassembly") t_stored = e["t1"].get<double>();
  }
  ASSERT_GT(t_stored, 0.0);

  const std::string page =
      "file://" + fs::absolute(out / "report.html").string() + "#replay=peg_in_hole.none.0&bare";
  std::string log;
  const auto full = screenshot(page + "&t=0", root, "full", log);
  const auto start = screenshot(page + "&t=0&only=component", root, "start", log);
  const auto stored =
      screenshot(page + "&t=" + std::to_string(t_stored) + "&only=component", root, "stored", log);
  const auto end = screenshot(page + "&t=end&only=component", root, "end", log);
  const std::size_t size = 3u * kWidth * kHeight;
  ASSERT_EQ(full.size(), size) << log;
  ASSERT_EQ(start.size(), size) << log;
  ASSERT_EQ(stored.size(), size) << log;
  ASSERT_EQ(end.size(), size) << log;

  // Not blank: the cell covers much of the canvas in many shades, not one background colour.
  std::set<std::uint32_t> colours;
  int off_background = 0;
  for (std::size_t i = 0; i < size; i += 3) {
    colours.insert((full[i] >> 3) << 10 | (full[i + 1] >> 3) << 5 | (full[i + 2] >> 3));
    const bool background = std::abs(full[i] - 0xee) < 6 && std::abs(full[i + 1] - 0xf0) < 6 &&
                            std::abs(full[i + 2] - 0xf3) < 6;
    off_background += background ? 0 : 1;
  }
  EXPECT_GT(colours.size(), 50u);
  EXPECT_GT(off_background, kWidth * kHeight / 5) << "the cell covers under a fifth of the view";

  // The peg taken out and stored moves hundreds of pixels; put back within 2 mm, it is where it
  // was to the pixel (one pixel is about 2 mm here).
  const int moved = changed_pixels(start, stored);
  const int back = changed_pixels(start, end);
  EXPECT_GT(moved, 300) << "the stored peg should change the picture";
  EXPECT_LT(back, moved / 10) << "at the end the parts should be back where they were";
  std::cout << "[          ] pixels changed: stored " << moved << ", end " << back << "\n";
  if (!::testing::Test::HasFailure()) fs::remove_all(root);
}

}  // namespace
}  // namespace maintbot::cli
