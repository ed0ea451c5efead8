// `maintbot validate`: a model checked (structure and geometry) and summarized. Unlike the other
// commands it reports every geometric error, not just the first, and with --json prints a
// document on errors too: {valid: false, errors: [{file, line, col, message}], warnings: []}.
#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <vector>

#include "maintbot/cli/commands.hpp"
#include "maintbot/cli/internal.hpp"
#include "maintbot/model/geometry_check.hpp"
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
          {"components", components},
          {"contacts", contacts},
          {"tools", tools}};
}

}  // namespace

int validate_command(const std::string& file, bool json, bool lenient, std::ostream& out,
                     std::ostream& err) {
  nlohmann::json errors = nlohmann::json::array();
  std::optional<model::Assembly> assembly;
  std::vector<model::GeometryIssue> issues;
  try {
    assembly.emplace(model::load_assembly(resolve_scenario(file), model::GeometryPolicy::kLenient));
    issues = model::check_geometry(*assembly);
  } catch (const InputError& e) {
    if (!json) throw;
    err << e.what() << "\n";
    errors.push_back(issue_json(e.where(), e.message()));
    const nlohmann::json document{
        {"valid", false}, {"errors", errors}, {"warnings", nlohmann::json::array()}};
    out << document.dump(2) << "\n";
    return kBadInput;
  }
  nlohmann::json warnings = nlohmann::json::array();
  for (const model::GeometryIssue& issue : issues) {
    nlohmann::json j = issue_json(issue.where, issue.message);
    j["contact"] = issue.contact;
    (lenient ? warnings : errors).push_back(j);
    err << (lenient ? warning_text(issue) : issue.located()) << "\n";
  }
  if (!lenient && !issues.empty()) {
    err << fmt::format("maintbot: {} geometric error{} (--lenient makes them warnings)\n",
                       issues.size(), issues.size() == 1 ? "" : "s");
  }
  const bool valid = errors.empty();
  if (json) {
    nlohmann::json j = assembly_json(*assembly);
    j["valid"] = valid;
    j["errors"] = errors;
    j["warnings"] = warnings;
    out << j.dump(2) << "\n";
  } else if (valid) {
    out << model::summarize(*assembly)
        << (warnings.empty() ? std::string("valid\n")
                             : fmt::format("valid, with {} geometric warning{}\n", warnings.size(),
                                           warnings.size() == 1 ? "" : "s"));
  }
  return valid ? kSuccess : kBadInput;
}

}  // namespace maintbot::cli::internal
