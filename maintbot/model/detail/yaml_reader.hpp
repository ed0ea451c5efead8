// Walks a YAML document with the file name at hand, so every error can say where it is
// (file:line:col). The one reader of maintbot's YAML inputs: model's loader and cad's import
// overrides. Not installed (detail/): yaml-cpp stays private to the modules that read YAML.
#pragma once

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>

#include "maintbot/core/error.hpp"
#include "maintbot/core/pose.hpp"
#include "maintbot/core/units.hpp"

namespace maintbot::model::internal {

class YamlReader {
 public:
  explicit YamlReader(std::string file) : file_(std::move(file)) {}

  [[nodiscard]] const std::string& file() const { return file_; }

  [[nodiscard]] SourceLocation at(const YAML::Node& node) const {
    const YAML::Mark mark = node.Mark();
    if (mark.line < 0) return {file_, 0, 0};
    return {file_, static_cast<std::size_t>(mark.line) + 1,
            static_cast<std::size_t>(mark.column) + 1};
  }

  // The document in `text`; a syntax error is an InputError at its line and column.
  [[nodiscard]] YAML::Node parse(const std::string& text) const {
    try {
      return YAML::Load(text);
    } catch (const YAML::ParserException& e) {
      throw InputError({file_, static_cast<std::size_t>(std::max(e.mark.line, 0)) + 1,
                        static_cast<std::size_t>(std::max(e.mark.column, 0)) + 1},
                       "YAML syntax error: " + e.msg);
    }
  }

  [[noreturn]] void fail(const YAML::Node& node, const std::string& message,
                         std::string subject = {}) const {
    throw InputError(at(node), message, std::move(subject));
  }

  void expect_map(const YAML::Node& node, std::string_view context) const {
    if (!node.IsMap()) fail(node, fmt::format("{}: wrong type, expected a mapping", context));
  }

  void expect_sequence(const YAML::Node& node, std::string_view context) const {
    if (!node.IsSequence()) fail(node, fmt::format("{}: wrong type, expected a list", context));
  }

  // Rejects keys outside `allowed` (typos would otherwise be silently ignored).
  void check_keys(const YAML::Node& map, std::initializer_list<std::string_view> allowed,
                  std::string_view context) const {
    expect_map(map, context);
    for (const auto& entry : map) {
      const std::string key = entry.first.Scalar();
      bool known = false;
      for (std::string_view a : allowed) known = known || key == a;
      if (!known) {
        std::string list;
        for (std::string_view a : allowed) list += fmt::format("{}{}", list.empty() ? "" : ", ", a);
        fail(entry.first, fmt::format("{}: unknown key '{}' (allowed: {})", context, key, list),
             key);
      }
    }
  }

  [[nodiscard]] YAML::Node require(const YAML::Node& map, std::string_view key,
                                   std::string_view context) const {
    const YAML::Node value = map[std::string(key)];
    if (!value) fail(map, fmt::format("{}: missing field '{}'", context, key), std::string(key));
    return value;
  }

  [[nodiscard]] double number(const YAML::Node& node, std::string_view what) const {
    if (node.IsScalar()) {
      try {
        return node.as<double>();
      } catch (const YAML::Exception&) {
      }
    }
    fail(node, fmt::format("{}: wrong type, expected a number", what), std::string(what));
  }

  [[nodiscard]] double finite_number(const YAML::Node& node, std::string_view what) const {
    const double v = number(node, what);
    if (!std::isfinite(v)) fail(node, fmt::format("{}: must be finite", what), std::string(what));
    return v;
  }

  [[nodiscard]] double non_negative(const YAML::Node& node, std::string_view what) const {
    const double v = finite_number(node, what);
    if (v < 0.0)
      fail(node, fmt::format("{}: must not be negative (got {})", what, v), std::string(what));
    return v;
  }

  [[nodiscard]] double positive(const YAML::Node& node, std::string_view what) const {
    const double v = finite_number(node, what);
    if (!(v > 0.0))
      fail(node, fmt::format("{}: must be positive (got {})", what, v), std::string(what));
    return v;
  }

  [[nodiscard]] int positive_int(const YAML::Node& node, std::string_view what) const {
    if (node.IsScalar()) {
      try {
        const int v = node.as<int>();
        if (v > 0) return v;
      } catch (const YAML::Exception&) {
      }
    }
    fail(node, fmt::format("{}: wrong type, expected a positive integer", what), std::string(what));
  }

  [[nodiscard]] std::string string(const YAML::Node& node, std::string_view what) const {
    if (!node.IsScalar()) fail(node, fmt::format("{}: wrong type, expected a string", what));
    return node.Scalar();
  }

  [[nodiscard]] Vector3 vector3(const YAML::Node& node, std::string_view what) const {
    if (!node.IsSequence() || node.size() != 3) {
      fail(node, fmt::format("{}: wrong type, expected a list of three numbers", what),
           std::string(what));
    }
    return {finite_number(node[0], what), finite_number(node[1], what),
            finite_number(node[2], what)};
  }

  // A direction: non-zero and finite, returned normalized.
  [[nodiscard]] Vector3 direction(const YAML::Node& node, std::string_view what) const {
    const Vector3 v = vector3(node, what);
    if (v.norm() < 1e-12) {
      fail(node, fmt::format("{}: zero vector, a direction needs a length", what),
           std::string(what));
    }
    return v.normalized();
  }

  // Degrees to radians; a finite angle above DBL_MAX / pi would overflow to infinity on the way.
  [[nodiscard]] double radians(const YAML::Node& node, double angle_deg,
                               std::string_view what) const {
    const double angle_rad = deg_to_rad(angle_deg);
    if (!std::isfinite(angle_rad)) {
      fail(node, fmt::format("{}: {} degrees is out of range", what, angle_deg), std::string(what));
    }
    return angle_rad;
  }

  // {xyz: [x, y, z], rpy_deg: [r, p, y]}, both optional.
  [[nodiscard]] Pose pose(const YAML::Node& node, std::string_view what) const {
    check_keys(node, {"xyz", "rpy_deg"}, what);
    Vector3 p = Vector3::Zero();
    Vector3 rpy = Vector3::Zero();
    if (node["xyz"]) p = vector3(node["xyz"], fmt::format("{}.xyz", what));
    if (node["rpy_deg"]) {
      const std::string ctx = fmt::format("{}.rpy_deg", what);
      const Vector3 deg = vector3(node["rpy_deg"], ctx);
      for (int i = 0; i < 3; ++i) rpy[i] = radians(node["rpy_deg"][i], deg[i], ctx);
    }
    return pose_from_xyz_rpy(p, rpy);
  }

  template <typename Enum, std::size_t N>
  [[nodiscard]] Enum choice(const YAML::Node& node,
                            const std::pair<std::string_view, Enum> (&options)[N],
                            std::string_view what) const {
    const std::string value = string(node, what);
    std::string list;
    for (const auto& [name, e] : options) {
      if (name == value) return e;
      list += fmt::format("{}{}", list.empty() ? "" : ", ", name);
    }
    fail(node, fmt::format("{}: unknown value '{}' (expected one of {})", what, value, list),
         value);
  }

 private:
  std::string file_;
};

}  // namespace maintbot::model::internal
