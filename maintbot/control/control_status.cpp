#include "maintbot/control/control_status.hpp"

namespace maintbot::control {

std::string_view to_string(ControlStatus status) noexcept {
  switch (status) {
    case ControlStatus::kOk:
      return "ok";
    case ControlStatus::kLimited:
      return "limited";
    case ControlStatus::kInsufficientFeatures:
      return "insufficient_features";
    case ControlStatus::kStoppedForceLimit:
      return "stopped_force_limit";
    case ControlStatus::kStoppedStaleSensor:
      return "stopped_stale_sensor";
    case ControlStatus::kStoppedNonFinite:
      return "stopped_non_finite";
    case ControlStatus::kNotConfigured:
      return "not_configured";
  }
  return "unknown";
}

}  // namespace maintbot::control
