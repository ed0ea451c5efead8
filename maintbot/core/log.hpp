// Logging goes to stderr through spdlog, so `--json` output on stdout stays clean.
#pragma once

#include <string_view>

namespace maintbot {

enum class LogLevel { kTrace, kDebug, kInfo, kWarn, kError, kOff };

// Installs a colourless stderr logger as spdlog's default. Safe to call more than once.
void setup_logging(LogLevel level);

// Parses "trace", "debug", "info", "warn", "error", "off"; throws InputError otherwise.
[[nodiscard]] LogLevel parse_log_level(std::string_view name);

}  // namespace maintbot
