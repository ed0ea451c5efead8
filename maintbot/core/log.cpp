#include "maintbot/core/log.hpp"

#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include <string>

#include "maintbot/core/error.hpp"

namespace maintbot {

void setup_logging(LogLevel level) {
  auto logger = spdlog::get("maintbot");
  if (!logger) {
    logger = spdlog::stderr_logger_mt("maintbot");
    logger->set_pattern("[%H:%M:%S.%e] [%l] %v");
    spdlog::set_default_logger(logger);
  }
  static constexpr spdlog::level::level_enum kLevels[] = {
      spdlog::level::trace, spdlog::level::debug, spdlog::level::info,
      spdlog::level::warn,  spdlog::level::err,   spdlog::level::off};
  spdlog::set_level(kLevels[static_cast<int>(level)]);
}

LogLevel parse_log_level(std::string_view name) {
  if (name == "trace") return LogLevel::kTrace;
  if (name == "debug") return LogLevel::kDebug;
  if (name == "info") return LogLevel::kInfo;
  if (name == "warn") return LogLevel::kWarn;
  if (name == "error") return LogLevel::kError;
  if (name == "off") return LogLevel::kOff;
  throw InputError({}, "unknown log level '" + std::string(name) +
                           "' (expected trace, debug, info, warn, error or off)");
}

}  // namespace maintbot
