#include "maintbot/cad/scenario_writer.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>

#include "maintbot/cad/overrides.hpp"
#include "maintbot/core/units.hpp"

namespace maintbot::cad {
namespace {

namespace fs = std::filesystem;

// To `decimals` places (nanometres for lengths: below anything a CAD file means), without
// trailing zeros; -0 prints as 0.
std::string num(double v, int decimals = 9) {
  std::string s = fmt::format("{:.{}f}", v, decimals);
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  return s == "-0" ? "0" : s;
}

std::string vec(const Vector3& v, int resolution = 9) {
  return fmt::format("[{}, {}, {}]", num(v.x(), resolution), num(v.y(), resolution),
                     num(v.z(), resolution));
}

std::string pose(const Pose& X) {
  const Vector3 rpy = rpy_from_rotation(X.linear());
  const Vector3 deg(rad_to_deg(rpy.x()), rad_to_deg(rpy.y()), rad_to_deg(rpy.z()));
  if (deg.cwiseAbs().maxCoeff() < 1e-6) return fmt::format("{{xyz: {}}}", vec(X.translation()));
  return fmt::format("{{xyz: {}, rpy_deg: {}}}", vec(X.translation()), vec(deg, 6));
}

std::string quoted(const std::string& s) { return "\"" + s + "\""; }

std::string shape(const model::Shape& s) {
  if (s.type == model::ShapeType::kBox)
    return fmt::format("{{type: box, size: {}}}", vec(s.box_size));
  return fmt::format("{{type: cylinder, radius: {}, length: {}}}", num(s.radius), num(s.length));
}

std::string feature(const model::Feature& f) {
  std::string out = fmt::format(
      "{{name: {}, type: {}, point: {}, {}: {}", f.name, model::to_string(f.type), vec(f.p_CF),
      f.type == model::FeatureType::kAxis ? "direction" : "normal", vec(f.n_C, 12));
  if (f.radius > 0.0) out += fmt::format(", radius: {}", num(f.radius));
  return out + "}";
}

void write_file(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
  if (!out) throw InputError({file.string(), 0, 0}, "cannot write the file");
}

nlohmann::json items(const std::vector<ReportItem>& list) {
  nlohmann::json out = nlohmann::json::array();
  for (const ReportItem& i : list) out.push_back({{"subject", i.subject}, {"text", i.text}});
  return out;
}

}  // namespace

std::string assembly_yaml(const model::AssemblyData& data) {
  std::string y = fmt::format(
      "# Written by `maintbot import` ({}); the import report (import-report.txt) says what\n"
      "# was found and what was guessed. Edit import-overrides.yaml, not this file, to keep your\n"
      "# changes over a re-import.\n",
      data.description);
  y += fmt::format("name: {}\ndescription: {}\nassembly_pose: {}\n", quoted(data.name),
                   quoted(data.description), pose(data.X_WA));
  const CameraIntrinsics& cam = data.camera.intrinsics;
  y += fmt::format(
      "camera: {{width: {}, height: {}, fx: {}, fy: {}, cx: {}, cy: {}, rate_hz: {}}}\n", cam.width,
      cam.height, cam.fx, cam.fy, cam.cx, cam.cy, data.camera.rate_hz);
  y += fmt::format("uncertainty: {{position_m: {}, rotation_deg: {}}}\n\ntools:\n",
                   num(data.uncertainty.position), num(rad_to_deg(data.uncertainty.rotation), 6));
  for (const model::Tool& t : data.tools) {
    y += fmt::format("  - name: {}\n    kind: {}\n    rack_pose: {}\n    mass: {}\n", t.name,
                     model::to_string(t.kind), pose(t.X_WR), num(t.mass));
    if (t.kind == model::ToolKind::kScrewdriver) {
      y += fmt::format("    max_torque_Nm: {}\n", num(t.max_torque));
    } else {
      y += fmt::format("    max_opening: {}\n    grip_force_N: {}\n", num(t.max_opening),
                       num(t.grip_force));
    }
  }
  y += "\ncomponents:\n";
  for (const model::Component& c : data.components) {
    y += fmt::format("  - name: {}\n    kind: {}\n    mass: {}\n    pose: {}\n    shape: {}\n",
                     quoted(c.name), model::to_string(c.kind), num(c.mass, 9), pose(c.X_AC),
                     shape(c.shape));
    if (!c.features.empty()) {
      y += "    features:\n";
      for (const model::Feature& f : c.features) y += "      - " + feature(f) + "\n";
    }
    if (c.X_WS) y += fmt::format("    storage: {}\n", pose(*c.X_WS));
    y += "\n";
  }
  y += "contacts:\n";
  if (data.contacts.empty()) y += "  []\n";
  for (const model::Contact& k : data.contacts) {
    const model::Component& a = data.components[k.component_a];
    const model::Component& b = data.components[k.component_b];
    y += fmt::format("  - {{name: {}, type: {}, a: {}, b: {}", quoted(k.name),
                     model::to_string(k.type), quoted(a.name + "." + a.features[k.feature_a].name),
                     quoted(b.name + "." + b.features[k.feature_b].name));
    if (k.type == model::ContactType::kScrewed) {
      y += fmt::format(", pitch: {}, thread_length: {}", num(k.pitch), num(k.thread_length));
    }
    y += "}\n";
  }
  return y;
}

nlohmann::json report_json(const ImportResult& result) {
  const ImportReport& r = result.report;
  nlohmann::json solids = nlohmann::json::array();
  for (const SolidReport& s : r.solids) {
    nlohmann::json inertia = nlohmann::json::array();
    for (int i = 0; i < 3; ++i) {
      inertia.push_back({s.inertia_kg_m2(i, 0), s.inertia_kg_m2(i, 1), s.inertia_kg_m2(i, 2)});
    }
    solids.push_back({{"component", s.component},
                      {"source", s.source},
                      {"material", s.material},
                      {"volume_m3", s.volume_m3},
                      {"density_kg_m3", s.density_kg_m3},
                      {"mass_kg", s.mass_kg},
                      {"centre_of_mass",
                       {s.centre_of_mass_A.x(), s.centre_of_mass_A.y(), s.centre_of_mass_A.z()}},
                      {"inertia_kg_m2", inertia},
                      {"shape", s.shape_note},
                      {"bspline_planes", s.bspline_planes},
                      {"bspline_cylinders", s.bspline_cylinders},
                      {"mesh_triangles", s.mesh_triangles},
                      {"mesh_cylinders", s.mesh_cylinders},
                      {"worst_cylinder_fit_m", s.worst_cylinder_fit_m}});
  }
  nlohmann::json contacts = nlohmann::json::array();
  for (std::size_t i = 0; i < result.data.contacts.size(); ++i) {
    const model::Contact& k = result.data.contacts[i];
    nlohmann::json c{{"name", k.name},
                     {"type", model::to_string(k.type)},
                     {"a", result.data.components[k.component_a].name},
                     {"b", result.data.components[k.component_b].name}};
    if (k.type == model::ContactType::kScrewed) {
      c["pitch"] = k.pitch;
      c["thread_length"] = k.thread_length;
    }
    if (i < r.contacts.size()) {
      const ContactReport& m = r.contacts[i];
      const Vector3& d = m.direction_A;
      c["direction"] = {d.x(), d.y(), d.z()};
      c["from_bspline"] = m.from_bspline;
      c["from_mesh"] = m.from_mesh;
      if (m.from_mesh) c["fit_residual_m"] = m.fit_residual_m;
      if (k.type == model::ContactType::kPlanar) c["overlap_area_m2"] = m.overlap_area_m2;
      if (k.type == model::ContactType::kConcentric || k.type == model::ContactType::kScrewed) {
        c["clearance_m"] = m.clearance_m;
        c["axial_overlap_m"] = m.axial_overlap_m;
      }
    }
    contacts.push_back(c);
  }
  return {{"file", r.file},
          {"format", r.format},
          {"file_units", r.file_units},
          {"metres_per_file_unit", r.metres_per_file_unit},
          {"name", result.data.name},
          {"solids", solids},
          {"contacts", contacts},
          {"found", items(r.found)},
          {"guessed", items(r.guessed)},
          {"to_decide", items(r.to_decide)},
          {"overrides_applied", r.overrides_applied}};
}

std::string report_text(const ImportResult& result) {
  const ImportReport& r = result.report;
  std::string t = fmt::format("import of {} ({}, {} = {} m): {} solids, {} contacts\n", r.file,
                              r.format, r.file_units.empty() ? "units not given" : r.file_units,
                              r.metres_per_file_unit, r.solids.size(), result.data.contacts.size());
  t += "solids:\n";
  for (const SolidReport& s : r.solids) {
    t += fmt::format(
        "  {:<20} {:>10.3f} cm³ {:>9.4f} kg at {:g} kg/m³  centre ({:.4f}, {:.4f}, "
        "{:.4f}) m  [{}]\n",
        s.component, s.volume_m3 * 1e6, s.mass_kg, s.density_kg_m3, s.centre_of_mass_A.x(),
        s.centre_of_mass_A.y(), s.centre_of_mass_A.z(), s.source);
    if (s.bspline_planes + s.bspline_cylinders > 0) {
      t += fmt::format(
          "  {:<20} {} B-spline faces taken as planes, {} as cylinders (fit within "
          "{:.2g} mm)\n",
          "", s.bspline_planes, s.bspline_cylinders, s.worst_cylinder_fit_m * 1e3);
    }
    if (s.mesh_triangles > 0) {
      t += fmt::format("  {:<20} a mesh of {} triangles, {} cylinders fitted to its facets{}\n", "",
                       s.mesh_triangles, s.mesh_cylinders,
                       s.mesh_cylinders > 0
                           ? fmt::format(" (within {:.2g} mm)", s.worst_cylinder_fit_m * 1e3)
                           : "");
    }
  }
  for (const auto& [title, list] : {std::pair{"found", &r.found}, std::pair{"guessed", &r.guessed},
                                    std::pair{"left to you", &r.to_decide}}) {
    t += fmt::format("{} ({}):\n", title, list->size());
    for (const ReportItem& i : *list) {
      t += i.subject.empty() ? fmt::format("  - {}\n", i.text)
                             : fmt::format("  - {}: {}\n", i.subject, i.text);
    }
  }
  if (!r.overrides_applied.empty()) {
    t += fmt::format("overrides applied ({}):\n", r.overrides_applied.size());
    for (const std::string& o : r.overrides_applied) t += "  - " + o + "\n";
  }
  return t;
}

ScenarioFiles write_scenario(const ImportResult& result, const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir, ec)) {
    throw InputError({dir.string(), 0, 0}, "cannot create the output folder");
  }
  ScenarioFiles files{dir / "assembly.yaml", dir / "import-report.json", dir / "import-report.txt",
                      dir / "import-overrides.yaml", false};
  write_file(files.assembly, assembly_yaml(result.data));
  write_file(files.report_json, report_json(result).dump(2) + "\n");
  write_file(files.report_text, report_text(result));
  if (!fs::exists(files.overrides, ec)) {
    write_file(files.overrides, overrides_template(result.data));
    files.overrides_created = true;
  }
  return files;
}

}  // namespace maintbot::cad
