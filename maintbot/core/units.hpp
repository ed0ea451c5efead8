// Angle conversions; everything else in maintbot is SI (metres, seconds, newtons, radians).
#pragma once

#include <numbers>

namespace maintbot {

constexpr double deg_to_rad(double angle_deg) { return angle_deg * std::numbers::pi / 180.0; }
constexpr double rad_to_deg(double angle_rad) { return angle_rad * 180.0 / std::numbers::pi; }

}  // namespace maintbot
