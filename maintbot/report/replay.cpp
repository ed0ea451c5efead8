#include "maintbot/report/replay.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <string_view>

#include "maintbot/core/files.hpp"
#include "maintbot/experiments/shard.hpp"

// The bundled viewer, assembled into the library by viewer_blob.S.
extern "C" const char maintbot_viewer_js[];
extern "C" const char maintbot_viewer_js_end[];

namespace maintbot::report {
namespace {

using nlohmann::json;

constexpr char kBase64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

std::string base64(const std::vector<std::uint8_t>& bytes) {
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::uint32_t a = bytes[i];
    const std::uint32_t b = i + 1 < bytes.size() ? bytes[i + 1] : 0;
    const std::uint32_t c = i + 2 < bytes.size() ? bytes[i + 2] : 0;
    const std::uint32_t v = (a << 16) | (b << 8) | c;
    out += kBase64[(v >> 18) & 63];
    out += kBase64[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? kBase64[(v >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kBase64[v & 63] : '=';
  }
  return out;
}

std::vector<std::uint8_t> unbase64(std::string_view text) {
  std::vector<std::uint8_t> out;
  std::uint32_t v = 0;
  int bits = 0;
  for (const char ch : text) {
    const char* at = std::char_traits<char>::find(kBase64, 64, ch);
    if (at == nullptr) continue;  // '=' padding
    v = (v << 6) | static_cast<std::uint32_t>(at - kBase64);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<std::uint8_t>((v >> bits) & 0xFF));
    }
  }
  return out;
}

// The integer stream: zigzag-coded deltas as LEB128 varints, where a 0 is followed by the length
// of its run of zeros less one (bodies at rest give long runs of zeros).
class StreamWriter {
 public:
  void put(std::int64_t delta) {
    if (delta == 0) {
      ++zeros_;
      return;
    }
    flush();
    varint((static_cast<std::uint64_t>(delta) << 1) ^ static_cast<std::uint64_t>(delta >> 63));
  }
  std::vector<std::uint8_t> finish() {
    flush();
    return std::move(bytes_);
  }

 private:
  void flush() {
    if (zeros_ == 0) return;
    varint(0);
    varint(zeros_ - 1);
    zeros_ = 0;
  }
  void varint(std::uint64_t v) {
    while (v >= 0x80) {
      bytes_.push_back(static_cast<std::uint8_t>(v | 0x80));
      v >>= 7;
    }
    bytes_.push_back(static_cast<std::uint8_t>(v));
  }
  std::vector<std::uint8_t> bytes_;
  std::uint64_t zeros_ = 0;
};

json vec(const Vector3& v) { return {v.x(), v.y(), v.z()}; }

std::int64_t quantize(double value, double quantum) {
  return static_cast<std::int64_t>(std::llround(value / quantum));
}

}  // namespace

json replay_json(const experiments::TrialReplay& replay, const experiments::TrialRecord& record,
                 const std::string& key, const std::string& title) {
  const sim::Recording& r = replay.recording;
  const std::size_t nb = r.bodies.size();
  const std::size_t nf = r.frames();
  json bodies = json::array();
  for (const sim::RecordedBody& b : r.bodies) {
    json geoms = json::array();
    for (const sim::RecordedGeom& g : b.geoms) {
      json geom = {
          {"shape", sim::to_string(g.shape)},
          {"size", g.size},
          {"pos", vec(g.p_BG)},
          {"quat", {g.q_BG.w(), g.q_BG.x(), g.q_BG.y(), g.q_BG.z()}},
          {"rgba",
           {std::round(g.rgba[0] * 1000.0) / 1000.0, std::round(g.rgba[1] * 1000.0) / 1000.0,
            std::round(g.rgba[2] * 1000.0) / 1000.0, std::round(g.rgba[3] * 1000.0) / 1000.0}}};
      if (g.mesh >= 0) geom["mesh"] = g.mesh;
      geoms.push_back(std::move(geom));
    }
    bodies.push_back({{"name", b.name}, {"kind", sim::to_string(b.kind)}, {"geoms", geoms}});
  }
  json meshes = json::array();
  for (const sim::RecordedMesh& m : r.meshes) {
    meshes.push_back({{"vertices", m.vertices}, {"triangles", m.triangles}});
  }
  // A body moves when any frame puts it a quantum away from its first pose.
  std::vector<int> moving;
  json pose0 = json::array();
  for (std::size_t b = 0; b < nb; ++b) {
    pose0.push_back(nf > 0 ? json(r.pose(0, b)) : json::array());
    bool moves = false;
    for (std::size_t f = 1; f < nf && !moves; ++f) {
      for (std::size_t k = 0; k < 7 && !moves; ++k) {
        const double quantum = k < 3 ? kPositionQuantum : kQuaternionQuantum;
        moves = quantize(r.pose(f, b)[k], quantum) != quantize(r.pose(0, b)[k], quantum);
      }
    }
    if (moves) moving.push_back(static_cast<int>(b));
  }
  // Frame-major: the time, then x y z qw qx qy qz of each moving body, each as the change from
  // the frame before. A quaternion keeps the sign of the one before (q and -q are one rotation).
  StreamWriter stream;
  std::vector<std::int64_t> last(1 + 7 * moving.size(), 0);
  std::vector<Eigen::Vector4d> last_q(moving.size(), Eigen::Vector4d(1, 0, 0, 0));
  for (std::size_t f = 0; f < nf; ++f) {
    std::size_t channel = 0;
    const auto emit = [&](std::int64_t value) {
      stream.put(value - last[channel]);
      last[channel++] = value;
    };
    emit(quantize(r.t[f], kTimeQuantum));
    for (std::size_t m = 0; m < moving.size(); ++m) {
      const sim::BodyPose& p = r.pose(f, static_cast<std::size_t>(moving[m]));
      Eigen::Vector4d q(p[3], p[4], p[5], p[6]);
      if (f > 0 && q.dot(last_q[m]) < 0.0) q = -q;
      last_q[m] = q;
      for (int k = 0; k < 3; ++k) emit(quantize(p[static_cast<std::size_t>(k)], kPositionQuantum));
      for (int k = 0; k < 4; ++k) emit(quantize(q[k], kQuaternionQuantum));
    }
  }
  json timeline = json::array();
  for (const experiments::TimelineEntry& e : replay.timeline) {
    timeline.push_back({{"t0", e.t_start},
                        {"t1", e.t_end},
                        {"stage", e.stage},
                        {"primitive", e.primitive},
                        {"component", e.component},
                        {"tool", e.tool},
                        {"mode", e.mode},
                        {"axes", e.axes},
                        {"outcome", e.outcome}});
  }
  json events = json::array();
  for (const experiments::TimelineEvent& e : replay.events) {
    events.push_back({{"t", e.t},
                      {"component", e.component},
                      {"cause", e.cause},
                      {"signal", e.signal},
                      {"detail", e.detail},
                      {"recovery", e.recovery}});
  }
  json final_state = json::array();
  for (const experiments::ComponentCheck& c : record.final_state) {
    final_state.push_back({{"component", c.component},
                           {"position_error", c.position_error},
                           {"within_tolerance", c.within_tolerance}});
  }
  return {
      {"format", 1},
      {"key", key},
      {"title", title},
      {"success", record.success},
      {"reason", record.reason},
      {"t_exe", record.t_exe},
      {"rate_hz", r.rate_hz},
      {"t_execution_start", replay.t_execution_start},
      {"bodies", bodies},
      {"meshes", meshes},
      {"pose0", pose0},
      {"frames",
       {{"count", nf},
        {"moving", moving},
        {"quantum",
         {{"t", kTimeQuantum}, {"position", kPositionQuantum}, {"quaternion", kQuaternionQuantum}}},
        {"data", base64(stream.finish())}}},
      {"timeline", timeline},
      {"events", events},
      {"final_state", final_state}};
}

void write_replay(const std::filesystem::path& dir, const experiments::TrialRecord& record,
                  const experiments::TrialGroup& group) {
  if (!record.replay) return;
  const std::string key = experiments::trial_file_stem(group, record.index);
  const json document =
      replay_json(*record.replay, record, key, experiments::trial_name(group, record.index));
  std::error_code ec;
  std::filesystem::create_directories(dir / "replay", ec);
  write_file_atomically(dir / "replay" / (key + ".js"),
                        "(window.MAINTBOT_REPLAYS = window.MAINTBOT_REPLAYS || {})[" +
                            json(key).dump() + "] = " + document.dump() + ";\n",
                        "the replay");
}

DecodedFrames decode_frames(const json& replay) {
  DecodedFrames out;
  const json& frames = replay.at("frames");
  out.moving = frames.at("moving").get<std::vector<int>>();
  const std::size_t count = frames.at("count").get<std::size_t>();
  const std::size_t channels = 1 + 7 * out.moving.size();
  const std::vector<std::uint8_t> bytes = unbase64(frames.at("data").get<std::string>());
  std::vector<std::int64_t> values;
  std::size_t i = 0;
  const auto varint = [&] {
    std::uint64_t v = 0;
    for (int shift = 0; i < bytes.size(); shift += 7) {
      const std::uint8_t b = bytes[i++];
      v |= static_cast<std::uint64_t>(b & 0x7F) << shift;
      if ((b & 0x80) == 0) break;
    }
    return v;
  };
  while (i < bytes.size()) {
    const std::uint64_t u = varint();
    if (u == 0) {
      values.insert(values.end(), varint() + 1, 0);
    } else {
      values.push_back(static_cast<std::int64_t>(u >> 1) ^ -static_cast<std::int64_t>(u & 1));
    }
  }
  values.resize(count * channels, 0);  // trailing zeros of the last frames
  std::vector<std::int64_t> sum(channels, 0);
  for (std::size_t f = 0; f < count; ++f) {
    std::vector<double> pose;
    for (std::size_t c = 0; c < channels; ++c) {
      sum[c] += values[f * channels + c];
      const double quantum = c == 0            ? kTimeQuantum
                             : (c - 1) % 7 < 3 ? kPositionQuantum
                                               : kQuaternionQuantum;
      if (c == 0) {
        out.t.push_back(static_cast<double>(sum[c]) * quantum);
      } else {
        pose.push_back(static_cast<double>(sum[c]) * quantum);
      }
    }
    out.poses.push_back(std::move(pose));
  }
  return out;
}

std::string_view viewer_script() {
  return {maintbot_viewer_js,
          static_cast<std::size_t>(maintbot_viewer_js_end - maintbot_viewer_js)};
}

}  // namespace maintbot::report
