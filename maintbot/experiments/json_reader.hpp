// Type-checked reading of JSON documents that maintbot wrote (report.json, trial records): every
// member asked for is there and of its type, or an InputError names the file and the JSON path.
#pragma once

#include <fmt/format.h>

#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "maintbot/core/error.hpp"
#include "maintbot/core/pose.hpp"

namespace maintbot::experiments {

// Reads the members of one JSON object, naming the file and the JSON path of what is missing or of
// the wrong type (InputError): report.json and the trial records read back.
class JsonReader {
 public:
  JsonReader(const nlohmann::json& j, std::string path, const std::string& origin)
      : j_(j), path_(std::move(path)), origin_(origin) {
    if (!j_.is_object()) throw error("", "is not an object");
  }

  [[nodiscard]] const nlohmann::json& at(const char* key) const {
    if (!j_.contains(key)) throw error(key, "is missing");
    return j_[key];
  }
  // A number; null is NaN (what nlohmann writes for a NaN or an infinity).
  [[nodiscard]] double number(const char* key) const {
    const nlohmann::json& v = at(key);
    if (v.is_null()) return std::numeric_limits<double>::quiet_NaN();
    if (!v.is_number()) throw error(key, "is not a number");
    return v.get<double>();
  }
  template <class Int>
  [[nodiscard]] Int integer(const char* key) const {
    const nlohmann::json& v = at(key);
    if (!v.is_number_integer()) throw error(key, "is not an integer");
    return v.get<Int>();
  }
  [[nodiscard]] bool boolean(const char* key) const {
    const nlohmann::json& v = at(key);
    if (!v.is_boolean()) throw error(key, "is not true or false");
    return v.get<bool>();
  }
  // A boolean the writer leaves out where it does not apply.
  [[nodiscard]] std::optional<bool> optional_boolean(const char* key) const {
    if (!j_.contains(key)) return std::nullopt;
    return boolean(key);
  }
  [[nodiscard]] std::string string(const char* key) const {
    const nlohmann::json& v = at(key);
    if (!v.is_string()) throw error(key, "is not a string");
    return v.get<std::string>();
  }
  [[nodiscard]] const nlohmann::json& array(const char* key) const {
    const nlohmann::json& v = at(key);
    if (!v.is_array()) throw error(key, "is not a list");
    return v;
  }
  [[nodiscard]] std::vector<double> numbers(const char* key) const {
    std::vector<double> out;
    for (const nlohmann::json& v : array(key)) {
      if (v.is_null()) {
        out.push_back(std::numeric_limits<double>::quiet_NaN());
      } else if (v.is_number()) {
        out.push_back(v.get<double>());
      } else {
        throw error(key, "holds something that is not a number");
      }
    }
    return out;
  }
  [[nodiscard]] std::vector<std::string> strings(const char* key) const {
    std::vector<std::string> out;
    for (const nlohmann::json& v : array(key)) {
      if (!v.is_string()) throw error(key, "holds something that is not a string");
      out.push_back(v.get<std::string>());
    }
    return out;
  }
  // The object at `key` (or at element `index` of the list at `key`).
  [[nodiscard]] JsonReader object(const char* key) const { return {at(key), child(key), origin_}; }
  [[nodiscard]] std::string child(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
  }
  [[nodiscard]] const std::string& origin() const { return origin_; }

  [[nodiscard]] InputError error(const std::string& key, const std::string& what) const {
    const std::string where = key.empty() ? (path_.empty() ? "the report" : path_) : child(key);
    return InputError({origin_, 0, 0}, fmt::format("{} {}", where, what));
  }

 private:
  const nlohmann::json& j_;
  std::string path_;
  const std::string& origin_;
};

// Calls `read` with a Reader on every element of the list at `key`.
template <class Read>
void for_each_object(const JsonReader& r, const char* key, Read read) {
  const nlohmann::json& list = r.array(key);
  for (std::size_t i = 0; i < list.size(); ++i) {
    read(JsonReader(list[i], fmt::format("{}[{}]", r.child(key), i), r.origin()));
  }
}

inline Vector3 vector3(const nlohmann::json& v, const JsonReader& r, const char* key) {
  if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() ||
      !v[2].is_number()) {
    throw r.error(key, "holds something that is not [x, y, z]");
  }
  return {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
}

}  // namespace maintbot::experiments
