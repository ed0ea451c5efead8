// The one typed error for bad user input. It carries where the input came from so the CLI can
// print "file:line:col: message" and exit with code 2 (DESIGN.md, "Command line").
#pragma once

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>

namespace maintbot {

// Where a piece of input came from. Lines and columns are 1-based; 0 means unknown.
struct SourceLocation {
  std::string file;
  std::size_t line = 0;
  std::size_t column = 0;

  // "file:line:col", "file:line", "file" or "" depending on what is known.
  [[nodiscard]] std::string to_string() const;
};

class InputError : public std::runtime_error {
 public:
  // `message` says what is wrong; `subject` names the offending entity (a component, contact or
  // key) when there is one.
  InputError(SourceLocation where, std::string message, std::string subject = {});

  [[nodiscard]] const SourceLocation& where() const noexcept { return where_; }
  [[nodiscard]] const std::string& message() const noexcept { return message_; }
  [[nodiscard]] const std::string& subject() const noexcept { return subject_; }

 private:
  SourceLocation where_;
  std::string message_;
  std::string subject_;
};

// Thrown for inputs that are well-formed but cannot be acted on (for example an interlocked
// assembly). Also exit code 2 in the CLI, but it names entities rather than file positions.
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The robot device failed while running (a driver's connection is gone, a peer stopped
// answering): the run cannot go on, and a trial records it as a device failure.
class DeviceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace maintbot
