#include "maintbot/model/loader.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <initializer_list>
#include <optional>
#include <sstream>
#include <utility>

#include "maintbot/core/units.hpp"
#include "maintbot/model/detail/yaml_reader.hpp"

namespace maintbot::model {
namespace {

using Reader = internal::YamlReader;

constexpr std::pair<std::string_view, ComponentKind> kComponentKinds[] = {
    {"base", ComponentKind::kBase},   {"part", ComponentKind::kPart},
    {"peg", ComponentKind::kPeg},     {"screw", ComponentKind::kScrew},
    {"hose", ComponentKind::kHose},   {"cover", ComponentKind::kCover}};
constexpr std::pair<std::string_view, FeatureType> kFeatureTypes[] = {
    {"plane", FeatureType::kPlane}, {"axis", FeatureType::kAxis}, {"point", FeatureType::kPoint}};
constexpr std::pair<std::string_view, ContactType> kContactTypes[] = {
    {"planar", ContactType::kPlanar},
    {"concentric", ContactType::kConcentric},
    {"screwed", ContactType::kScrewed},
    {"point", ContactType::kPoint}};
constexpr std::pair<std::string_view, ToolKind> kToolKinds[] = {
    {"gripper", ToolKind::kGripper}, {"screwdriver", ToolKind::kScrewdriver}};
constexpr std::pair<std::string_view, ShapeType> kShapeTypes[] = {{"box", ShapeType::kBox},
                                                                  {"cylinder", ShapeType::kCylinder}};

Shape read_shape(const Reader& r, const YAML::Node& node, const std::string& ctx) {
  r.check_keys(node, {"type", "size", "radius", "length"}, ctx);
  Shape shape;
  shape.type = r.choice(r.require(node, "type", ctx), kShapeTypes, ctx + ".type");
  if (shape.type == ShapeType::kBox) {
    const YAML::Node size = r.require(node, "size", ctx);
    shape.box_size = r.vector3(size, ctx + ".size");
    if (!(shape.box_size.minCoeff() > 0.0)) {
      r.fail(size, ctx + ".size: every extent must be positive", "size");
    }
  } else {
    shape.radius = r.positive(r.require(node, "radius", ctx), ctx + ".radius");
    shape.length = r.positive(r.require(node, "length", ctx), ctx + ".length");
  }
  return shape;
}

Feature read_feature(const Reader& r, const YAML::Node& node, const std::string& component) {
  const std::string ctx0 = fmt::format("component '{}' feature", component);
  r.check_keys(node, {"name", "type", "point", "normal", "direction", "radius", "chamfer"},
               ctx0);
  Feature f;
  f.where = r.at(node);
  f.name = r.string(r.require(node, "name", ctx0), ctx0 + ".name");
  const std::string ctx = fmt::format("feature '{}.{}'", component, f.name);
  f.type = r.choice(r.require(node, "type", ctx), kFeatureTypes, ctx + ".type");
  if (node["point"]) f.p_CF = r.vector3(node["point"], ctx + ".point");
  // Axes have a direction; planes and points have a normal.
  const char* key = f.type == FeatureType::kAxis ? "direction" : "normal";
  const char* wrong = f.type == FeatureType::kAxis ? "normal" : "direction";
  if (node[wrong]) {
    r.fail(node[wrong], fmt::format("{}: {} {} feature takes '{}', not '{}'", ctx,
                                    f.type == FeatureType::kAxis ? "an" : "a", to_string(f.type),
                                    key, wrong),
           wrong);
  }
  f.n_C = r.direction(r.require(node, key, ctx), fmt::format("{}.{}", ctx, key));
  if (const YAML::Node radius = node["radius"]) {
    if (f.type != FeatureType::kAxis) {
      r.fail(radius, fmt::format("{}: only axis features take a 'radius'", ctx), "radius");
    }
    f.radius = r.positive(radius, ctx + ".radius");
  }
  if (const YAML::Node chamfer = node["chamfer"]) {
    if (f.type != FeatureType::kAxis || f.radius <= 0.0) {
      r.fail(chamfer, fmt::format("{}: only axis features with a 'radius' take a 'chamfer'", ctx),
             "chamfer");
    }
    f.chamfer = r.non_negative(chamfer, ctx + ".chamfer");
    if (f.chamfer >= f.radius) {
      r.fail(chamfer, fmt::format("{}: the chamfer ({} m) must be smaller than the radius ({} m)",
                                  ctx, f.chamfer, f.radius),
             "chamfer");
    }
  }
  return f;
}

Component read_component(const Reader& r, const YAML::Node& node) {
  r.check_keys(node,
               {"name", "kind", "mass", "pose", "shape", "features", "grasps", "markers",
                "storage"},
               "component");
  Component c;
  c.where = r.at(node);
  c.name = r.string(r.require(node, "name", "component"), "component.name");
  const std::string ctx = fmt::format("component '{}'", c.name);
  c.kind = r.choice(r.require(node, "kind", ctx), kComponentKinds, ctx + ".kind");
  c.mass = r.non_negative(r.require(node, "mass", ctx), ctx + ".mass");
  if (node["pose"]) c.X_AC = r.pose(node["pose"], ctx + ".pose");
  c.shape = read_shape(r, r.require(node, "shape", ctx), ctx + ".shape");
  if (const YAML::Node features = node["features"]) {
    r.expect_sequence(features, ctx + ".features");
    for (const auto& f : features) c.features.push_back(read_feature(r, f, c.name));
  }
  if (const YAML::Node grasps = node["grasps"]) {
    r.expect_sequence(grasps, ctx + ".grasps");
    for (const auto& g : grasps) {
      r.check_keys(g, {"name", "pose"}, ctx + " grasp");
      GraspFrame grasp;
      grasp.name = r.string(r.require(g, "name", ctx + " grasp"), ctx + " grasp.name");
      grasp.X_CG = r.pose(r.require(g, "pose", ctx + " grasp"), ctx + " grasp.pose");
      c.grasps.push_back(grasp);
    }
  }
  if (const YAML::Node markers = node["markers"]) {
    r.expect_sequence(markers, ctx + ".markers");
    for (const auto& m : markers) c.markers_C.push_back(r.vector3(m, ctx + ".markers"));
    if (c.markers_C.size() < 4) {
      r.fail(markers, fmt::format("{}.markers: {} points given; visual servoing needs at least four",
                                  ctx, c.markers_C.size()),
             "markers");
    }
  }
  if (const YAML::Node storage = node["storage"]) c.X_WS = r.pose(storage, ctx + ".storage");
  if (!c.is_base() && !c.X_WS) {
    r.fail(node, fmt::format("{}: missing field 'storage' (a removable component needs a storage "
                             "pose)", ctx),
           "storage");
  }
  return c;
}

// "component.feature" -> indices, with the reference's own location on failure.
std::pair<std::size_t, std::size_t> resolve_feature_ref(const Reader& r, const YAML::Node& node,
                                                        const std::vector<Component>& components,
                                                        const std::string& ctx) {
  const std::string ref = r.string(node, ctx);
  const auto dot = ref.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == ref.size()) {
    r.fail(node, fmt::format("{}: '{}' must be written component.feature", ctx, ref), ref);
  }
  const std::string component = ref.substr(0, dot);
  const std::string feature = ref.substr(dot + 1);
  for (std::size_t i = 0; i < components.size(); ++i) {
    if (components[i].name != component) continue;
    if (const auto f = components[i].find_feature(feature)) return {i, *f};
    r.fail(node, fmt::format("{}: component '{}' has no feature '{}'", ctx, component, feature),
           feature);
  }
  r.fail(node, fmt::format("{}: no component named '{}'", ctx, component), component);
}

Contact read_contact(const Reader& r, const YAML::Node& node,
                     const std::vector<Component>& components) {
  r.check_keys(node, {"name", "type", "a", "b", "pitch", "thread_length", "retention_force_N"},
               "contact");
  Contact k;
  k.where = r.at(node);
  k.name = r.string(r.require(node, "name", "contact"), "contact.name");
  const std::string ctx = fmt::format("contact '{}'", k.name);
  k.type = r.choice(r.require(node, "type", ctx), kContactTypes, ctx + ".type");
  std::tie(k.component_a, k.feature_a) =
      resolve_feature_ref(r, r.require(node, "a", ctx), components, ctx + ".a");
  std::tie(k.component_b, k.feature_b) =
      resolve_feature_ref(r, r.require(node, "b", ctx), components, ctx + ".b");
  if (k.type == ContactType::kScrewed) {
    k.pitch = r.positive(r.require(node, "pitch", ctx), ctx + ".pitch");
    k.thread_length = r.positive(r.require(node, "thread_length", ctx), ctx + ".thread_length");
  } else {
    for (const char* key : {"pitch", "thread_length"}) {
      if (node[key]) {
        r.fail(node[key], fmt::format("{}: '{}' applies only to screwed contacts", ctx, key), key);
      }
    }
  }
  if (node["retention_force_N"]) {
    k.retention_force = r.non_negative(node["retention_force_N"], ctx + ".retention_force_N");
  }
  return k;
}

Tool read_tool(const Reader& r, const YAML::Node& node) {
  r.check_keys(node,
               {"name", "kind", "rack_pose", "mass", "max_torque_Nm", "max_opening", "grip_force_N"},
               "tool");
  Tool t;
  t.where = r.at(node);
  t.name = r.string(r.require(node, "name", "tool"), "tool.name");
  const std::string ctx = fmt::format("tool '{}'", t.name);
  t.kind = r.choice(r.require(node, "kind", ctx), kToolKinds, ctx + ".kind");
  t.X_WR = r.pose(r.require(node, "rack_pose", ctx), ctx + ".rack_pose");
  t.mass = r.non_negative(r.require(node, "mass", ctx), ctx + ".mass");
  if (t.kind == ToolKind::kScrewdriver) {
    t.max_torque = r.positive(r.require(node, "max_torque_Nm", ctx), ctx + ".max_torque_Nm");
  } else {
    t.max_opening = r.positive(r.require(node, "max_opening", ctx), ctx + ".max_opening");
    t.grip_force = r.positive(r.require(node, "grip_force_N", ctx), ctx + ".grip_force_N");
    // Optional for a gripper: the torque the wrist may turn a gripped part with (a cap).
    if (node["max_torque_Nm"]) {
      t.max_torque = r.positive(node["max_torque_Nm"], ctx + ".max_torque_Nm");
    }
  }
  return t;
}

AssemblyData read_document(const Reader& r, const YAML::Node& root) {
  if (root.IsNull() || !root.IsDefined()) {
    throw InputError({r.file(), 1, 1}, "empty file: expected an assembly mapping");
  }
  r.check_keys(root,
               {"name", "description", "assembly_pose", "camera", "uncertainty", "tools",
                "components", "contacts", "faults"},
               "assembly");
  // `faults:` (issue 9) is read by experiments::load_scenario_faults; the model has no use for it.
  AssemblyData data;
  data.source_file = r.file();
  data.name = r.string(r.require(root, "name", "assembly"), "name");
  if (root["description"]) data.description = r.string(root["description"], "description");
  if (root["assembly_pose"]) data.X_WA = r.pose(root["assembly_pose"], "assembly_pose");
  if (const YAML::Node cam = root["camera"]) {
    r.check_keys(cam, {"width", "height", "fx", "fy", "cx", "cy", "rate_hz"}, "camera");
    CameraIntrinsics& c = data.camera.intrinsics;
    if (cam["width"]) c.width = r.positive_int(cam["width"], "camera.width");
    if (cam["height"]) c.height = r.positive_int(cam["height"], "camera.height");
    if (cam["fx"]) c.fx = r.positive(cam["fx"], "camera.fx");
    if (cam["fy"]) c.fy = r.positive(cam["fy"], "camera.fy");
    if (cam["cx"]) c.cx = r.finite_number(cam["cx"], "camera.cx");
    if (cam["cy"]) c.cy = r.finite_number(cam["cy"], "camera.cy");
    if (cam["rate_hz"]) data.camera.rate_hz = r.positive(cam["rate_hz"], "camera.rate_hz");
  }
  if (const YAML::Node u = root["uncertainty"]) {
    r.check_keys(u, {"position_m", "rotation_deg"}, "uncertainty");
    if (u["position_m"]) data.uncertainty.position = r.non_negative(u["position_m"], "uncertainty.position_m");
    if (u["rotation_deg"]) {
      data.uncertainty.rotation =
          r.radians(u["rotation_deg"], r.non_negative(u["rotation_deg"], "uncertainty.rotation_deg"),
                    "uncertainty.rotation_deg");
    }
  }
  if (const YAML::Node tools = root["tools"]) {
    r.expect_sequence(tools, "tools");
    for (const auto& t : tools) data.tools.push_back(read_tool(r, t));
  }
  const YAML::Node components = r.require(root, "components", "assembly");
  r.expect_sequence(components, "components");
  if (components.size() == 0) r.fail(components, "components: the assembly has no components");
  for (const auto& c : components) data.components.push_back(read_component(r, c));
  if (const YAML::Node contacts = root["contacts"]) {
    r.expect_sequence(contacts, "contacts");
    for (const auto& k : contacts) data.contacts.push_back(read_contact(r, k, data.components));
  }
  return data;
}

}  // namespace

Assembly load_assembly_from_string(std::string_view yaml, std::string file_label,
                                   GeometryPolicy geometry) {
  const Reader reader(std::move(file_label));
  const YAML::Node root = reader.parse(std::string(yaml));
  Assembly assembly(read_document(reader, root));
  if (geometry == GeometryPolicy::kStrict) require_geometry(assembly);
  return assembly;
}

Assembly load_assembly(const std::filesystem::path& file, GeometryPolicy geometry) {
  std::ifstream in(file, std::ios::binary);
  if (!in || std::filesystem::is_directory(file)) {
    throw InputError({file.string(), 0, 0}, "cannot read the file");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return load_assembly_from_string(text.str(), file.string(), geometry);
}

std::filesystem::path resolve_scenario(std::string_view argument,
                                       const std::vector<std::filesystem::path>& search_dirs) {
  namespace fs = std::filesystem;
  const fs::path arg{std::string(argument)};
  std::error_code ec;
  if (fs::is_regular_file(arg, ec)) return arg;
  if (fs::is_directory(arg, ec) && fs::is_regular_file(arg / "assembly.yaml", ec)) {
    return arg / "assembly.yaml";
  }
  std::string looked;
  if (arg.has_filename() && !arg.has_parent_path()) {
    for (const fs::path& dir : search_dirs) {
      const fs::path candidate = dir / arg / "assembly.yaml";
      if (fs::is_regular_file(candidate, ec)) return candidate;
      looked += fmt::format("{}{}", looked.empty() ? "" : ", ", (dir / arg).string());
    }
  }
  throw InputError({std::string(argument), 0, 0},
                   looked.empty() ? "no such scenario file or folder"
                                  : fmt::format("no such scenario (looked in {})", looked),
                   std::string(argument));
}

}  // namespace maintbot::model
