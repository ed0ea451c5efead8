#include "maintbot/core/error.hpp"

#include <fmt/format.h>

#include <utility>

namespace maintbot {

std::string SourceLocation::to_string() const {
  if (file.empty() && line == 0) return {};
  if (line == 0) return file;
  if (column == 0) return fmt::format("{}:{}", file, line);
  return fmt::format("{}:{}:{}", file, line, column);
}

namespace {
std::string compose(const SourceLocation& where, const std::string& message) {
  const std::string prefix = where.to_string();
  return prefix.empty() ? message : fmt::format("{}: {}", prefix, message);
}
}  // namespace

InputError::InputError(SourceLocation where, std::string message, std::string subject)
    : std::runtime_error(compose(where, message)),
      where_(std::move(where)),
      message_(std::move(message)),
      subject_(std::move(subject)) {}

}  // namespace maintbot
