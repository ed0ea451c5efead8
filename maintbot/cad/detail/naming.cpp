// Component names and material densities for the import (detail/assembly_builder.hpp).
#include <fmt/format.h>

#include <array>
#include <cctype>
#include <map>
#include <set>

#include "maintbot/cad/detail/assembly_builder.hpp"

namespace maintbot::cad::internal {
namespace {

std::string sanitize(const std::string& raw) {
  std::string out;
  for (const char ch : raw) {
    const auto c = static_cast<unsigned char>(ch);
    if (std::isalnum(c) || ch == '-') {
      out += static_cast<char>(std::tolower(c));
    } else if (!out.empty() && out.back() != '_') {
      out += '_';  // spaces, dots (the model's feature separator) and the rest
    }
  }
  while (!out.empty() && (out.back() == '_' || out.back() == '-')) out.pop_back();
  return out.empty() ? "part" : out;
}

}  // namespace

std::vector<std::string> unique_component_names(const std::vector<std::string>& names,
                                                const std::vector<std::vector<int>>& index_paths) {
  std::vector<std::string> clean;
  std::map<std::string, int> count;
  for (const std::string& n : names) ++count[clean.emplace_back(sanitize(n))];
  // The root's index says nothing when the file has one root.
  bool one_root = true;
  for (const auto& path : index_paths) one_root &= !path.empty() && path.front() == 1;
  std::set<std::string> taken;
  for (std::size_t i = 0; i < clean.size(); ++i) {
    if (count[clean[i]] == 1) taken.insert(clean[i]);
  }
  std::vector<std::string> out(clean.size());
  for (std::size_t i = 0; i < clean.size(); ++i) {
    if (count[clean[i]] == 1) {
      out[i] = clean[i];
      continue;
    }
    std::string name = clean[i];
    for (std::size_t k = one_root ? 1 : 0; k < index_paths[i].size(); ++k) {
      name += fmt::format("_{}", index_paths[i][k]);
    }
    while (!taken.insert(name).second) name += "_x";
    out[i] = name;
  }
  return out;
}

std::optional<double> density_of_material(std::string_view material) {
  std::string m(material);
  for (char& c : m) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  // First match wins: "stainless steel" before "steel".
  static constexpr std::array<std::pair<std::string_view, double>, 20> kDensities{
      {{"stainless", 8000}, {"edelstahl", 8000}, {"cast iron", 7200}, {"grauguss", 7200},
       {"steel", 7850},     {"stahl", 7850},     {"alumin", 2700},    {"brass", 8500},
       {"messing", 8500},   {"bronze", 8800},    {"copper", 8960},    {"kupfer", 8960},
       {"titan", 4430},     {"abs", 1050},       {"nylon", 1140},     {"polyamid", 1140},
       {"pom", 1410},       {"acetal", 1410},    {"rubber", 1100},    {"pla", 1240}}};
  for (const auto& [name, density] : kDensities) {
    if (m.find(name) != std::string::npos) return density;
  }
  return std::nullopt;
}

}  // namespace maintbot::cad::internal
