// The relational assembly model of the paper's section IV-A (after [24]): components with feature
// geometry FG ∈ {plane, axis, point}, and contacts between two components typed by their symbolic
// spatial relation SSR ∈ {congruent planes, concentric axes, screwed, point}. This is the CAD prior
// the task planner reasons on; perception later fuses observations into it.
//
// Conventions (all SI, frames in Drake monogram notation):
//  - The assembly frame A sits at X_WA in the world; a component C sits at X_AC in A.
//  - Feature points and directions are expressed in the component frame C.
//  - A plane feature's normal is the outward surface normal of its component's material. Two
//    congruent planes in contact therefore have opposite normals.
//  - An axis feature's direction points out of the hole/thread, the way the inserted component
//    leaves it (for a screw: the unscrewing direction of travel).
//  - A cylinder shape's axis is the component's z-axis; a box size is its full extent.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "maintbot/core/camera.hpp"
#include "maintbot/core/error.hpp"
#include "maintbot/core/pose.hpp"

namespace maintbot::model {

enum class ComponentKind { kBase, kPart, kPeg, kScrew, kHose, kCover };
enum class FeatureType { kPlane, kAxis, kPoint };
// Symbolic spatial relation of a contact.
enum class ContactType { kPlanar, kConcentric, kScrewed, kPoint };
enum class ToolKind { kGripper, kScrewdriver };
enum class ShapeType { kBox, kCylinder };

[[nodiscard]] std::string_view to_string(ComponentKind kind);
[[nodiscard]] std::string_view to_string(FeatureType type);
[[nodiscard]] std::string_view to_string(ContactType type);
[[nodiscard]] std::string_view to_string(ToolKind kind);
[[nodiscard]] std::string_view to_string(ShapeType type);

struct Shape {
  ShapeType type = ShapeType::kBox;
  Vector3 box_size = Vector3::Zero();  // full extents along C's x, y, z (box)
  double radius = 0.0;                 // cylinder, axis along C's z
  double length = 0.0;                 // cylinder
};

struct Feature {
  std::string name;
  FeatureType type = FeatureType::kPlane;
  Vector3 p_CF = Vector3::Zero();  // a point on the feature
  Vector3 n_C = Vector3::UnitZ();  // unit: plane/point outward normal, axis direction
  double radius = 0.0;             // axis: radius of the shaft or bore (m), 0 if not modelled
  double chamfer = 0.0;            // axis: 45° lead-in at the bore's mouth (m), 0 if none
  SourceLocation where;
};

struct GraspFrame {
  std::string name;
  Pose X_CG = Pose::Identity();  // the tool-centre pose at grasp, in the component frame
};

struct Component {
  std::string name;
  ComponentKind kind = ComponentKind::kPart;
  double mass = 0.0;  // kg
  Pose X_AC = Pose::Identity();
  Shape shape;
  std::vector<Feature> features;
  std::vector<GraspFrame> grasps;
  std::vector<Vector3> markers_C;  // point features for visual servoing, in C
  std::optional<Pose> X_WS;        // storage pose for the removed component (world)
  SourceLocation where;

  // A base component belongs to the machine and is never removed.
  [[nodiscard]] bool is_base() const { return kind == ComponentKind::kBase; }
  [[nodiscard]] std::optional<std::size_t> find_feature(std::string_view feature_name) const;
};

struct Contact {
  std::string name;
  ContactType type = ContactType::kPlanar;
  std::size_t component_a = 0;
  std::size_t feature_a = 0;
  std::size_t component_b = 0;
  std::size_t feature_b = 0;
  double pitch = 0.0;            // m per revolution (screwed)
  double thread_length = 0.0;    // m of engaged thread (screwed)
  double retention_force = 0.0;  // N needed to separate along the axis (e.g. a hose plug)
  SourceLocation where;

  [[nodiscard]] bool involves(std::size_t component) const {
    return component_a == component || component_b == component;
  }
  [[nodiscard]] std::size_t other(std::size_t component) const {
    return component_a == component ? component_b : component_a;
  }
};

struct Tool {
  std::string name;
  ToolKind kind = ToolKind::kGripper;
  Pose X_WR = Pose::Identity();  // pose of the tool in its rack slot (world)
  double mass = 0.0;             // kg
  double max_torque = 0.0;       // N·m (screwdriver; a gripper's wrist turning a part, 0: none)
  double max_opening = 0.0;      // m (gripper)
  double grip_force = 0.0;       // N (gripper)
  SourceLocation where;
};

// The eye-in-hand camera a scenario describes: core's intrinsics (a 320x240 image with 300 px
// focal length unless the file says otherwise) and its frame rate.
struct Camera {
  CameraIntrinsics intrinsics{300.0, 300.0, 160.0, 120.0, 320, 240};
  double rate_hz = 20.0;  // vision rate of the paper's section VI-B
};

// How far the real world may deviate from the CAD prior (used to randomize trials).
struct Uncertainty {
  double position = 0.003;  // m, per axis (uniform ±)
  double rotation = 0.035;  // rad, about z (uniform ±)
};

// Everything the loader reads, as plain mutable data. Programs (generators, tests) fill it and
// hand it to Assembly, which validates it once and then keeps it const.
struct AssemblyData {
  std::string name;
  std::string description;
  Pose X_WA = Pose::Identity();
  std::vector<Component> components;
  std::vector<Contact> contacts;
  std::vector<Tool> tools;
  Camera camera;
  Uncertainty uncertainty;
  std::string source_file;  // empty for assemblies built in code
};

class Assembly {
 public:
  // Validates the cross-references and geometry (see validate()) and throws InputError with the
  // offending entity's location and name.
  explicit Assembly(AssemblyData data);

  [[nodiscard]] const std::string& name() const { return data_.name; }
  [[nodiscard]] const std::string& description() const { return data_.description; }
  [[nodiscard]] const Pose& X_WA() const { return data_.X_WA; }
  [[nodiscard]] const std::vector<Component>& components() const { return data_.components; }
  [[nodiscard]] const std::vector<Contact>& contacts() const { return data_.contacts; }
  [[nodiscard]] const std::vector<Tool>& tools() const { return data_.tools; }
  [[nodiscard]] const Camera& camera() const { return data_.camera; }
  [[nodiscard]] const Uncertainty& uncertainty() const { return data_.uncertainty; }
  [[nodiscard]] const std::string& source_file() const { return data_.source_file; }
  [[nodiscard]] const AssemblyData& data() const { return data_; }

  [[nodiscard]] const Component& component(std::size_t i) const { return data_.components.at(i); }
  [[nodiscard]] const Contact& contact(std::size_t i) const { return data_.contacts.at(i); }
  [[nodiscard]] std::optional<std::size_t> find_component(std::string_view name) const;
  [[nodiscard]] std::optional<std::size_t> find_tool(std::string_view name) const;
  [[nodiscard]] std::optional<std::size_t> find_tool(ToolKind kind) const;
  // Indices of the contacts a component takes part in (precomputed).
  [[nodiscard]] const std::vector<std::size_t>& contacts_of(std::size_t component) const {
    return contacts_of_.at(component);
  }

  // The part a retaining contact latches (the plug that clicks in and takes a pull to come
  // out): its `a` side, or `b` when `a` is a base; nullopt for a contact without retention.
  [[nodiscard]] std::optional<std::size_t> latched_part(std::size_t contact) const;

  // World pose of component i according to the model.
  [[nodiscard]] Pose X_WC(std::size_t i) const { return data_.X_WA * component(i).X_AC; }
  // Feature f of component c as a world point and a unit world direction.
  [[nodiscard]] Vector3 feature_point_W(std::size_t c, std::size_t f) const;
  [[nodiscard]] Vector3 feature_direction_W(std::size_t c, std::size_t f) const;

 private:
  void validate() const;

  AssemblyData data_;
  std::vector<std::vector<std::size_t>> contacts_of_;
};

// Angular tolerance for "congruent" (anti-parallel plane normals) and "concentric" (parallel
// axes) contacts in the model: 1 degree.
inline constexpr double kModelAngleTolerance = 0.0174533;

// How well a contact's feature directions (world or any one frame) agree with its relation, as
// the cosine of the angle between them: congruent planes have opposite normals (-n_a·n_b),
// concentric and screwed axes are parallel either way (|n_a·n_b|); a point contact always agrees.
[[nodiscard]] double contact_alignment(ContactType type, const Vector3& n_a,
                                       const Vector3& n_b) noexcept;
// Within kModelAngleTolerance, with `margin` added to the cosine it must reach.
[[nodiscard]] bool contact_aligned(ContactType type, const Vector3& n_a, const Vector3& n_b,
                                   double margin = 0.0) noexcept;

}  // namespace maintbot::model
