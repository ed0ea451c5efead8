// A nominal Executor without physics: every motion reaches its goal, every tool command works.
// `maintbot program` runs the interpreter on it to print the program the robot would run in the
// nominal state; the interpreter's tests use it and a scripted variant with injected failures.
#pragma once

#include <functional>
#include <optional>

#include "maintbot/model/assembly.hpp"
#include "maintbot/skills/executor.hpp"

namespace maintbot::skills {

// Rough time model of the nominal cell, for durations in the dry run.
struct NominalTiming {
  double linear_speed = 0.10;    // m/s, position-controlled moves
  double angular_speed = 0.50;   // rad/s
  double contact_speed = 0.01;   // m/s, force-controlled strokes
  double fine_duration = 2.0;    // s per visual-servoing AP
  double tool_duration = 1.0;    // s per tool command (t_n)
  double spindle_rate = 6.283;   // rad/s of the screwdriver
  double wrist_rate = 1.0;       // rad/s of a gripper turning stroke
};

// Turns of thread `component` has in the model (0 if it is not screwed).
[[nodiscard]] double thread_turns(const model::Assembly& assembly, std::size_t component);

class NominalExecutor : public Executor {
 public:
  explicit NominalExecutor(const model::Assembly& assembly, NominalTiming timing = {});

  [[nodiscard]] ApResult execute(const SkillPrimitive& ap, const WorldState& world) override;

  // A hook to script failures: called before an AP runs with its index in this executor; a
  // returned result replaces the nominal outcome (its readings are filled in from the state).
  using Script = std::function<std::optional<ApResult>(std::size_t index, const SkillPrimitive&)>;
  void set_script(Script script) { script_ = std::move(script); }

 private:
  const model::Assembly& assembly_;
  NominalTiming timing_;
  Script script_;
  std::size_t count_ = 0;
  // Gripper turning strokes done on the current component, to report when the thread lets go.
  double turned_angle_ = 0.0;
};

}  // namespace maintbot::skills
