#include "maintbot/model/summary.hpp"

#include <fmt/format.h>

#include <string>

#include "maintbot/core/units.hpp"

namespace maintbot::model {
namespace {

// Nine characters wide, in units that keep the figure: kg from 1 kg, grams below (a 4 g screw
// in kg to three places keeps one digit, a 0.4 g washer none).
std::string mass_text(double mass_kg) {
  if (mass_kg >= 1.0) return fmt::format("{:6.3f} kg", mass_kg);
  if (mass_kg >= 0.001) return fmt::format("{:7.1f} g", mass_kg * 1e3);
  return fmt::format("{:7.3f} g", mass_kg * 1e3);
}

}  // namespace

std::string summarize(const Assembly& assembly) {
  std::string out = fmt::format("assembly '{}'", assembly.name());
  if (!assembly.description().empty()) out += fmt::format(": {}", assembly.description());
  out += "\n";
  const Vector3 p = assembly.X_WA().translation();
  out += fmt::format("  assembly frame at ({:.3f}, {:.3f}, {:.3f}) m in the world\n", p.x(), p.y(),
                     p.z());
  out += fmt::format("  components ({}):\n", assembly.components().size());
  for (std::size_t i = 0; i < assembly.components().size(); ++i) {
    const Component& c = assembly.component(i);
    const Vector3 pc = assembly.X_WC(i).translation();
    const std::string shape =
        c.shape.type == ShapeType::kBox
            ? fmt::format("box {:.3f}x{:.3f}x{:.3f}", c.shape.box_size.x(), c.shape.box_size.y(),
                          c.shape.box_size.z())
            : fmt::format("cylinder r={:.4f} l={:.3f}", c.shape.radius, c.shape.length);
    out += fmt::format("    {:<10} {:<6} {}  {:<30} at ({:.3f}, {:.3f}, {:.3f})  "
                       "{} features, {} contacts, {} markers\n",
                       c.name, to_string(c.kind), mass_text(c.mass), shape, pc.x(), pc.y(), pc.z(),
                       c.features.size(), assembly.contacts_of(i).size(), c.markers_C.size());
  }
  out += fmt::format("  contacts ({}):\n", assembly.contacts().size());
  for (const Contact& k : assembly.contacts()) {
    const Component& a = assembly.component(k.component_a);
    const Component& b = assembly.component(k.component_b);
    std::string extra;
    if (k.type == ContactType::kScrewed) {
      extra = fmt::format("  pitch {:.2f} mm, thread {:.1f} mm", k.pitch * 1e3,
                          k.thread_length * 1e3);
    }
    if (k.retention_force > 0.0) extra += fmt::format("  retention {:.0f} N", k.retention_force);
    out += fmt::format("    {:<18} {:<10} {}.{} - {}.{}{}\n", k.name, to_string(k.type), a.name,
                       a.features[k.feature_a].name, b.name, b.features[k.feature_b].name, extra);
  }
  out += fmt::format("  tools ({}):\n", assembly.tools().size());
  for (const Tool& t : assembly.tools()) {
    const Vector3 pr = t.X_WR.translation();
    const std::string extra = t.kind == ToolKind::kScrewdriver
                                  ? fmt::format("max torque {:.2f} N·m", t.max_torque)
                                  : fmt::format("opening {:.0f} mm, grip {:.0f} N",
                                                t.max_opening * 1e3, t.grip_force);
    out += fmt::format("    {:<14} {:<11} rack at ({:.3f}, {:.3f}, {:.3f})  {}\n", t.name,
                       to_string(t.kind), pr.x(), pr.y(), pr.z(), extra);
  }
  const CameraIntrinsics& cam = assembly.camera().intrinsics;
  out += fmt::format("  camera {}x{} px, f = ({:.0f}, {:.0f}) px, {:.0f} Hz; uncertainty ±{:.1f} mm, "
                     "±{:.1f}°\n",
                     cam.width, cam.height, cam.fx, cam.fy, assembly.camera().rate_hz,
                     assembly.uncertainty().position * 1e3,
                     rad_to_deg(assembly.uncertainty().rotation));
  return out;
}

}  // namespace maintbot::model
