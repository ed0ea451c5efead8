#include "maintbot/planning/plan.hpp"

namespace maintbot::planning {

std::string_view to_string(Mp mp) {
  switch (mp) {
    case Mp::kMove: return "move";
    case Mp::kTwist: return "twist";
    case Mp::kPut: return "put";
    case Mp::kPull: return "pull";
  }
  return "?";
}

std::string_view to_string(Sdof sdof) {
  switch (sdof) {
    case Sdof::kFix: return "fix";
    case Sdof::kLin: return "lin";
    case Sdof::kRot: return "rot";
    case Sdof::kFits: return "fits";
    case Sdof::kAgpp: return "agpp";
    case Sdof::kFree: return "free";
  }
  return "?";
}

std::string_view to_string(PlanSense sense) {
  return sense == PlanSense::kDisassembly ? "disassembly" : "assembly";
}

}  // namespace maintbot::planning
