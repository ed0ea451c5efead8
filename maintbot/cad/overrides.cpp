#include "maintbot/cad/overrides.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <sstream>

#include "maintbot/model/detail/yaml_reader.hpp"

namespace maintbot::cad {
namespace {

using Reader = model::internal::YamlReader;

constexpr std::pair<std::string_view, model::ToolKind> kTools[] = {
    {"gripper", model::ToolKind::kGripper}, {"screwdriver", model::ToolKind::kScrewdriver}};

ComponentOverride read_component(const Reader& r, const YAML::Node& node, const std::string& name) {
  const std::string ctx = fmt::format("override '{}'", name);
  r.check_keys(node, {"pitch", "thread_length", "tool", "storage", "density_kg_m3", "base"}, ctx);
  ComponentOverride o;
  o.where = r.at(node);
  if (node["pitch"]) o.pitch_m = r.positive(node["pitch"], ctx + ".pitch");
  if (node["thread_length"]) {
    o.thread_length_m = r.positive(node["thread_length"], ctx + ".thread_length");
  }
  if (node["tool"]) o.tool = r.choice(node["tool"], kTools, ctx + ".tool");
  if (node["storage"]) o.storage = r.pose(node["storage"], ctx + ".storage");
  if (node["density_kg_m3"]) {
    o.density_kg_m3 = r.positive(node["density_kg_m3"], ctx + ".density_kg_m3");
  }
  if (const YAML::Node base = node["base"]) {
    try {
      o.base = base.as<bool>();
    } catch (const YAML::Exception&) {
      r.fail(base, ctx + ".base: wrong type, expected true or false", "base");
    }
  }
  return o;
}

}  // namespace

Overrides parse_overrides(const std::string& yaml, const std::string& file_label) {
  const Reader r(file_label);
  const YAML::Node root = r.parse(yaml);
  Overrides out;
  out.source_file = file_label;
  if (root.IsNull() || !root.IsDefined()) return out;  // every line commented out
  r.check_keys(root, {"components"}, "overrides");
  const YAML::Node components = root["components"];
  if (!components || components.IsNull()) return out;
  r.expect_map(components, "overrides.components");
  for (const auto& entry : components) {
    const std::string name = r.string(entry.first, "overrides.components key");
    if (entry.second.IsNull()) continue;
    out.components.emplace(name, read_component(r, entry.second, name));
  }
  return out;
}

Overrides load_overrides(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) return {};
  std::ifstream in(file, std::ios::binary);
  if (!in || std::filesystem::is_directory(file, ec)) {
    throw InputError({file.string(), 0, 0}, "cannot read the overrides file");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return parse_overrides(text.str(), file.string());
}

std::string overrides_template(const model::AssemblyData& data) {
  std::string out =
      "# Your decisions for this import; `maintbot import` reads this file again on every\n"
      "# re-import and never overwrites it. Uncomment and edit what you want to fix:\n"
      "#   pitch, thread_length (m): of the screwed contacts the component turns in\n"
      "#   tool: screwdriver (a fastener) or gripper (a plain part)\n"
      "#   storage: {xyz: [x, y, z], rpy_deg: [r, p, y]}  where the removed part is put (world)\n"
      "#   density_kg_m3: its material's density;  base: true/false  (never removed)\n"
      "components:\n";
  for (const model::Component& c : data.components) {
    out += fmt::format("#  {}: {{{}}}\n", c.name,
                       c.kind == model::ComponentKind::kScrew ? "pitch: 0.0008, tool: screwdriver"
                       : c.is_base()                          ? "base: true"
                                                              : "density_kg_m3: 7850");
  }
  return out;
}

}  // namespace maintbot::cad
