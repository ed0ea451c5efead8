#include "maintbot/cad/fasteners.hpp"

#include <array>
#include <cctype>
#include <cmath>
#include <string>

namespace maintbot::cad {
namespace {

// ISO 261 (ISO 724 basic dimensions), the coarse pitch of each preferred and second-choice size.
constexpr std::array<IsoThread, 32> kCoarse{
    {{1.0, 0.25}, {1.2, 0.25}, {1.4, 0.3},  {1.6, 0.35}, {2.0, 0.4},  {2.5, 0.45}, {3.0, 0.5},
     {3.5, 0.6},  {4.0, 0.7},  {5.0, 0.8},  {6.0, 1.0},  {8.0, 1.25}, {10.0, 1.5}, {12.0, 1.75},
     {14.0, 2.0}, {16.0, 2.0}, {18.0, 2.5}, {20.0, 2.5}, {22.0, 2.5}, {24.0, 3.0}, {27.0, 3.0},
     {30.0, 3.5}, {33.0, 3.5}, {36.0, 4.0}, {39.0, 4.0}, {42.0, 4.5}, {45.0, 4.5}, {48.0, 5.0},
     {52.0, 5.0}, {56.0, 5.5}, {60.0, 5.5}, {64.0, 6.0}}};

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

template <typename Diameter>
std::optional<IsoThread> closest(double diameter_mm, double tolerance_mm, Diameter of) {
  std::optional<IsoThread> best;
  double best_error = tolerance_mm;
  for (const IsoThread& t : kCoarse) {
    const double error = std::abs(of(t) - diameter_mm);
    if (error <= best_error) best = t, best_error = error;
  }
  return best;
}

// A decimal number at s[i...]; advances i.
std::optional<double> number_at(const std::string& s, std::size_t& i) {
  const std::size_t start = i;
  while (i < s.size() &&
         (std::isdigit(static_cast<unsigned char>(s[i])) || s[i] == '.' || s[i] == ',')) {
    ++i;
  }
  if (i == start) return std::nullopt;
  std::string digits = s.substr(start, i - start);
  for (char& c : digits) c = c == ',' ? '.' : c;
  try {
    return std::stod(digits);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace

FastenerName fastener_from_name(std::string_view name) {
  const std::string n = lower(name);
  const auto has = [&](std::string_view word) { return n.find(word) != std::string::npos; };
  if (has("nut") || has("mutter")) return FastenerName::kNut;
  if (has("bolt") || has("bolzen")) return FastenerName::kBolt;
  if (has("screw") || has("schraube")) return FastenerName::kScrew;
  return FastenerName::kNone;
}

std::span<const IsoThread> iso_coarse_threads() { return kCoarse; }

std::optional<IsoThread> iso_coarse_by_nominal(double diameter_mm, double tolerance_mm) {
  return closest(diameter_mm, tolerance_mm,
                 [](const IsoThread& t) { return t.nominal_diameter_mm; });
}

std::optional<IsoThread> iso_coarse_by_tap_drill(double diameter_mm, double tolerance_mm) {
  return closest(diameter_mm, tolerance_mm,
                 [](const IsoThread& t) { return t.nominal_diameter_mm - t.pitch_mm; });
}

std::optional<NamedThread> thread_from_name(std::string_view name) {
  const std::string n = lower(name);
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (n[i] != 'm') continue;
    // "M" must start a token: not the m of "mm" or of a word.
    if (i > 0 && std::isalpha(static_cast<unsigned char>(n[i - 1]))) continue;
    std::size_t j = i + 1;
    const std::optional<double> d = number_at(n, j);
    if (!d || !iso_coarse_by_nominal(*d, 1e-9)) continue;
    NamedThread t{*d, std::nullopt};
    if (j < n.size() && (n[j] == 'x' || n[j] == '*')) {
      std::size_t k = j + 1;
      const std::optional<double> p = number_at(n, k);
      if (p && *p > 0.0 && *p < 0.5 * *d) t.pitch_mm = *p;  // M5x0.8: a pitch; M5x16: a length
    }
    return t;
  }
  return std::nullopt;
}

}  // namespace maintbot::cad
