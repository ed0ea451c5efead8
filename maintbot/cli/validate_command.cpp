// `maintbot validate`: a model checked (structure and geometry) and summarized.
#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <ostream>

#include "maintbot/cli/commands.hpp"
#include "maintbot/cli/internal.hpp"
#include "maintbot/model/loader.hpp"
#include "maintbot/model/summary.hpp"

namespace maintbot::cli::internal {
namespace {

nlohmann::json assembly_json(const model::Assembly& a) {
  nlohmann::json components = nlohmann::json::array();
  for (std::size_t i = 0; i < a.components().size(); ++i) {
    const model::Component& c = a.component(i);
    components.push_back({{"name", c.name},
                          {"kind", model::to_string(c.kind)},
                          {"mass", c.mass},
                          {"position", vec_json(a.X_WC(i).translation())},
                          {"features", c.features.size()},
                          {"markers", c.markers_C.size()}});
  }
  nlohmann::json contacts = nlohmann::json::array();
  for (const model::Contact& k : a.contacts()) {
    contacts.push_back({{"name", k.name},
                        {"type", model::to_string(k.type)},
                        {"a", a.component(k.component_a).name},
                        {"b", a.component(k.component_b).name}});
  }
  nlohmann::json tools = nlohmann::json::array();
  for (const model::Tool& t : a.tools()) {
    tools.push_back({{"name", t.name}, {"kind", model::to_string(t.kind)}});
  }
  return {{"name", a.name()},
          {"valid", true},
          {"components", components},
          {"contacts", contacts},
          {"tools", tools}};
}

}  // namespace

int validate_command(const std::string& file, bool json, std::ostream& out) {
  const model::Assembly assembly = load_scenario(file);
  if (json) {
    out << assembly_json(assembly).dump(2) << "\n";
  } else {
    out << model::summarize(assembly) << "valid\n";
  }
  return kSuccess;
}

}  // namespace maintbot::cli::internal
