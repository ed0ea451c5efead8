// `maintbot import`: a STEP or IGES assembly, or an STL, OBJ or glTF mesh, to a scenario folder
// (assembly.yaml, the import report, an overrides template); prints the report as text or as one
// JSON document.
#include <fmt/format.h>

#include <ostream>

#include "maintbot/cad/import.hpp"
#include "maintbot/cad/scenario_writer.hpp"
#include "maintbot/cli/commands.hpp"
#include "maintbot/cli/internal.hpp"

namespace maintbot::cli::internal {

int import_command(const ImportRequest& request, std::ostream& out, std::ostream& err) {
  namespace fs = std::filesystem;
  const fs::path file(request.file);
  const fs::path dir =
      request.out_dir.empty() ? fs::path("out") / file.stem() : fs::path(request.out_dir);
  cad::ImportOptions options;
  options.density_kg_m3 = request.density_kg_m3;
  if (!request.units.empty()) {
    options.units = cad::parse_length_unit(request.units);
    if (!options.units) {
      throw InputError({request.file, 0, 0},
                       fmt::format("--units '{}': expected mm, m or in", request.units));
    }
  }
  // The user's decisions from an earlier import of this folder.
  options.overrides = cad::load_overrides(dir / "import-overrides.yaml");
  const cad::ImportResult result = cad::import_cad(file, options);
  const cad::ScenarioFiles files = cad::write_scenario(result, dir);
  if (request.json) {
    nlohmann::json j = cad::report_json(result);
    j["scenario"] = fs::absolute(files.assembly).string();
    out << j.dump(2) << "\n";
  } else {
    out << cad::report_text(result);
    out << fmt::format("wrote {} (plan it: maintbot plan {})\n", files.assembly.string(),
                       dir.string());
  }
  if (files.overrides_created) {
    err << fmt::format("maintbot import: edit {} to keep your decisions over a re-import\n",
                       files.overrides.string());
  }
  return kSuccess;
}

}  // namespace maintbot::cli::internal
