// Outcome of one real-time control step. update() functions return it instead of throwing, so the
// caller (the skill interpreter) can react to a stop without leaving the real-time path.
#pragma once

#include <cstdint>
#include <string_view>

namespace maintbot::control {

// Ordered by severity: combine() keeps the most severe. Everything from kInsufficientFeatures on
// means the command sent to the robot is zero.
enum class ControlStatus : std::uint8_t {
  kOk,                    // command computed, no bound active
  kLimited,               // a velocity, acceleration or joint-position bound scaled the command
  kInsufficientFeatures,  // IBVS: too few or mismatched point features, visual servoing impossible
  kStoppedForceLimit,     // contact force or torque above its bound
  kStoppedStaleSensor,    // watchdog: joint state, wrench or image features older than allowed
  kStoppedNonFinite,      // a NaN or infinity in an input or an intermediate result
  kNotConfigured,         // update() before configure()
};

// True when the status means "the robot was commanded to stand still".
[[nodiscard]] constexpr bool is_stop(ControlStatus status) noexcept {
  return status >= ControlStatus::kInsufficientFeatures;
}

// The more severe of two statuses.
[[nodiscard]] constexpr ControlStatus combine(ControlStatus a, ControlStatus b) noexcept {
  return a > b ? a : b;
}

[[nodiscard]] std::string_view to_string(ControlStatus status) noexcept;

}  // namespace maintbot::control
