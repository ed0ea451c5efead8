#include "maintbot/planning/generator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>

namespace maintbot::planning {
namespace {

using model::ComponentKind;
using model::ContactType;
using model::FeatureType;

constexpr double kLevelHeight = 0.02;  // box thickness in stacks and trees
constexpr double kScrewLength = 0.03;
constexpr double kThreadLength = 0.008;
constexpr double kPitch = 0.0007;

class Builder {
 public:
  Builder() {
    data_.name = "generated";
    data_.description = "synthetic assembly";
    for (const auto& [name, kind, x] :
         {std::tuple{"gripper", model::ToolKind::kGripper, 0.10},
          std::tuple{"screwdriver", model::ToolKind::kScrewdriver, 0.22}}) {
      model::Tool t;
      t.name = name;
      t.kind = kind;
      t.X_WR = Pose(Eigen::Translation3d(x, 0.42, 0.05));
      t.mass = 0.7;
      t.max_torque = 3.0;
      t.max_opening = 0.1;
      t.grip_force = 60.0;
      data_.tools.push_back(t);
    }
    base_ = add_box(ComponentKind::kBase, Vector3(0, 0, -0.01), Vector3(1.0, 1.0, 0.02));
    base_top_ = add_plane(base_, "top", Vector3(0, 0, 0.01), Vector3::UnitZ());
  }

  [[nodiscard]] std::size_t base() const { return base_; }
  [[nodiscard]] std::size_t base_top() const { return base_top_; }
  [[nodiscard]] std::size_t parts() const { return data_.components.size() - 1; }
  [[nodiscard]] Vector3 position(std::size_t c) const {
    return data_.components[c].X_AC.translation();
  }
  [[nodiscard]] double width(std::size_t c) const {
    return data_.components[c].shape.box_size.x();
  }
  // The base, centred on A's origin, grown to hold every unit the layout put down: the grid runs
  // past 1 m, and a part beside the base would lie on nothing (model/geometry_check.hpp).
  model::AssemblyData take() {
    double reach = 0.5;
    for (const model::Component& c : data_.components) {
      const Vector3 p = c.X_AC.translation();
      const double half = c.shape.type == model::ShapeType::kBox ? 0.5 * c.shape.box_size.x()
                                                                  : c.shape.radius;
      reach = std::max({reach, std::abs(p.x()) + half, std::abs(p.y()) + half});
    }
    data_.components[base_].shape.box_size.head<2>().setConstant(2.0 * reach);
    return std::move(data_);
  }

  std::size_t add_box(ComponentKind kind, const Vector3& p_AC, const Vector3& size) {
    model::Component c;
    c.kind = kind;
    c.name = fmt::format("{}_{}", model::to_string(kind), data_.components.size());
    c.mass = 0.1;
    c.X_AC = Pose(Eigen::Translation3d(p_AC));
    c.shape.type = model::ShapeType::kBox;
    c.shape.box_size = size;
    return push(std::move(c));
  }

  std::size_t add_cylinder(ComponentKind kind, const Vector3& p_AC, double radius, double length) {
    model::Component c;
    c.kind = kind;
    c.name = fmt::format("{}_{}", model::to_string(kind), data_.components.size());
    c.mass = 0.01;
    c.X_AC = Pose(Eigen::Translation3d(p_AC));
    c.shape.type = model::ShapeType::kCylinder;
    c.shape.radius = radius;
    c.shape.length = length;
    return push(std::move(c));
  }

  std::size_t add_plane(std::size_t c, std::string name, const Vector3& p, const Vector3& n) {
    return add_feature(c, std::move(name), FeatureType::kPlane, p, n, 0.0);
  }
  std::size_t add_axis(std::size_t c, std::string name, const Vector3& p, double radius) {
    return add_feature(c, std::move(name), FeatureType::kAxis, p, Vector3::UnitZ(), radius);
  }

  void contact(ContactType type, std::size_t ca, std::size_t fa, std::size_t cb, std::size_t fb) {
    model::Contact k;
    k.name = fmt::format("k{}", data_.contacts.size());
    k.type = type;
    k.component_a = ca;
    k.feature_a = fa;
    k.component_b = cb;
    k.feature_b = fb;
    if (type == ContactType::kScrewed) {
      k.pitch = kPitch;
      k.thread_length = kThreadLength;
    }
    data_.contacts.push_back(std::move(k));
  }

  // A box of height h lying with its bottom on (c, top feature) at xy, z = top of c.
  std::size_t box_on(std::size_t below, std::size_t below_top, const Vector3& p_top,
                     double box_width) {
    const std::size_t c = add_box(ComponentKind::kPart, p_top + Vector3(0, 0, kLevelHeight / 2),
                                  Vector3(box_width, box_width, kLevelHeight));
    const std::size_t bottom =
        add_plane(c, "bottom", Vector3(0, 0, -kLevelHeight / 2), -Vector3::UnitZ());
    add_plane(c, "top", Vector3(0, 0, kLevelHeight / 2), Vector3::UnitZ());
    contact(ContactType::kPlanar, c, bottom, below, below_top);
    return c;
  }

  // A screw through `upper` (whose top feature is upper_top) into `lower`; p_top_upper is where
  // its axis meets upper's top surface.
  void screw(std::size_t upper, std::size_t upper_top, std::size_t lower,
             const Vector3& p_top_upper) {
    const Vector3& p_W = p_top_upper;
    const double upper_height = p_top_upper.z() - (position(upper).z() - height(upper) / 2);
    const Vector3 p_lower_top = p_top_upper - Vector3(0, 0, upper_height);
    const std::size_t thread = add_axis(lower, fmt::format("thread_{}", data_.components.size()),
                                        p_lower_top - position(lower), 0.002);
    const std::size_t bore = add_axis(upper, fmt::format("bore_{}", data_.components.size()),
                                      p_top_upper - position(upper), 0.0022);
    // Head 3 mm proud of the upper top; the screw reaches kThreadLength into lower.
    const double bottom_z = p_lower_top.z() - kThreadLength;
    const double top_z = bottom_z + kScrewLength;
    const std::size_t s =
        add_cylinder(ComponentKind::kScrew, Vector3(p_W.x(), p_W.y(), (bottom_z + top_z) / 2),
                     0.0035, kScrewLength);
    const std::size_t shaft = add_axis(s, "shaft", Vector3::Zero(), 0.002);
    const std::size_t head = add_plane(
        s, "head_bottom", Vector3(0, 0, p_top_upper.z() - position(s).z()), -Vector3::UnitZ());
    contact(ContactType::kScrewed, s, shaft, lower, thread);
    contact(ContactType::kPlanar, s, head, upper, upper_top);
    contact(ContactType::kConcentric, s, shaft, upper, bore);
  }

  // A plug (peg or hose) inserted `depth` into a port on c's top surface at xy, resting on a
  // shoulder (hose) or on the hole bottom (peg).
  void plug(ComponentKind kind, std::size_t c, std::size_t c_top, const Vector3& p_top_W,
            double depth) {
    const double length = 0.04;
    const std::size_t port =
        add_axis(c, fmt::format("port_{}", data_.components.size()), p_top_W - position(c), 0.004);
    const std::size_t p =
        add_cylinder(kind, p_top_W + Vector3(0, 0, length / 2 - depth), 0.004, length);
    const std::size_t shaft = add_axis(p, "shaft", Vector3::Zero(), 0.004);
    contact(ContactType::kConcentric, p, shaft, c, port);
    if (kind == ComponentKind::kHose) {
      const std::size_t shoulder =
          add_plane(p, "shoulder", Vector3(0, 0, depth - length / 2), -Vector3::UnitZ());
      contact(ContactType::kPlanar, p, shoulder, c, c_top);
    } else {
      const std::size_t bottom =
          add_plane(p, "bottom", Vector3(0, 0, -length / 2), -Vector3::UnitZ());
      const std::size_t hole_bottom =
          add_plane(c, fmt::format("hole_bottom_{}", p),
                    p_top_W - position(c) - Vector3(0, 0, depth), Vector3::UnitZ());
      contact(ContactType::kPlanar, p, bottom, c, hole_bottom);
    }
  }

  [[nodiscard]] double height(std::size_t c) const {
    const model::Shape& s = data_.components[c].shape;
    return s.type == model::ShapeType::kBox ? s.box_size.z() : s.length;
  }

 private:
  std::size_t push(model::Component c) {
    if (c.kind != ComponentKind::kBase) {
      const double k = static_cast<double>(data_.components.size());
      c.X_WS = Pose(Eigen::Translation3d(-1.0 - 0.001 * k, 0.5, 0.0));
    }
    data_.components.push_back(std::move(c));
    return data_.components.size() - 1;
  }

  std::size_t add_feature(std::size_t c, std::string name, FeatureType type, const Vector3& p,
                          const Vector3& n, double radius) {
    model::Feature f;
    f.name = std::move(name);
    f.type = type;
    f.p_CF = p;
    f.n_C = n;
    f.radius = radius;
    data_.components[c].features.push_back(std::move(f));
    return data_.components[c].features.size() - 1;
  }

  model::AssemblyData data_;
  std::size_t base_ = 0;
  std::size_t base_top_ = 0;
};

// Lays units out on a grid of 0.1 m cells starting at `origin`, column after column.
class Layout {
 public:
  explicit Layout(double origin_x) : origin_x_(origin_x) {}
  Vector3 next() {
    const std::size_t column = i_ / kRows, row = i_ % kRows;  // whole cells, no fraction
    ++i_;
    return {origin_x_ + 0.1 * static_cast<double>(column), 0.1 * static_cast<double>(row), 0.0};
  }

 private:
  static constexpr std::size_t kRows = 20;
  double origin_x_;
  std::size_t i_ = 0;
};

using Rng = std::mt19937_64;

bool chance(Rng& rng, double p) { return std::uniform_real_distribution<double>(0, 1)(rng) < p; }
std::size_t pick(Rng& rng, std::size_t lo, std::size_t hi) {
  return std::uniform_int_distribution<std::size_t>(lo, hi)(rng);
}

// Columns of boxes; a level is screwed to the one below (2 screws) with probability 0.3; a column
// may end in a peg.
void stacks(Builder& b, Rng& rng, std::size_t budget, Layout& layout) {
  const std::size_t target = b.parts() + budget;
  while (b.parts() < target) {
    const Vector3 p0 = layout.next();
    std::size_t below = b.base(), below_top = b.base_top();
    Vector3 top = p0;
    const std::size_t levels = pick(rng, 2, 8);
    for (std::size_t l = 0; l < levels && b.parts() < target; ++l) {
      const std::size_t c = b.box_on(below, below_top, top, 0.06);
      top.z() += kLevelHeight;
      if (below != b.base() && target - b.parts() >= 2 && chance(rng, 0.3)) {
        for (const double dx : {-0.02, 0.02}) b.screw(c, 1, below, top + Vector3(dx, 0, 0));
      }
      below = c;
      below_top = 1;
    }
    if (b.parts() < target && below != b.base() && chance(rng, 0.3)) {
      b.plug(ComponentKind::kPeg, below, 1, top, 0.012);
    }
  }
}

// Plates on the base, each held by 2 or 4 screws; some carry a push-in hose.
void screwed_grid(Builder& b, Rng& rng, std::size_t budget, Layout& layout) {
  const std::size_t target = b.parts() + budget;
  while (target - b.parts() >= 3) {
    const Vector3 p = layout.next();
    const std::size_t plate = b.box_on(b.base(), b.base_top(), p, 0.08);
    const Vector3 top = p + Vector3(0, 0, kLevelHeight);
    const std::size_t room = target - b.parts();
    const bool four = room >= 4 && chance(rng, 0.5);
    const double d = 0.03;
    const std::vector<Vector3> corners =
        four ? std::vector<Vector3>{{-d, -d, 0}, {d, -d, 0}, {d, d, 0}, {-d, d, 0}}
             : std::vector<Vector3>{{-d, 0, 0}, {d, 0, 0}};
    for (const Vector3& o : corners) b.screw(plate, 1, b.base(), top + o);
    if (b.parts() < target && chance(rng, 0.3)) b.plug(ComponentKind::kHose, plate, 1, top, 0.01);
  }
}

// Parts lying on a parent, 1-3 children each, a child screwed to its parent with probability 0.2.
void tree(Builder& b, Rng& rng, std::size_t budget, Layout& layout) {
  const std::size_t target = b.parts() + budget;
  while (b.parts() < target) {
    const Vector3 p = layout.next();
    std::vector<std::pair<std::size_t, Vector3>> frontier{
        {b.box_on(b.base(), b.base_top(), p, 0.08), p + Vector3(0, 0, kLevelHeight)}};
    for (std::size_t f = 0; f < frontier.size() && b.parts() < target; ++f) {
      const auto [parent, top] = frontier[f];
      const std::size_t children = pick(rng, 1, 3);
      // Three children side by side within the parent's footprint (a third of its width each,
      // at most 20 mm), so each lies on it and a screw through a child's middle meets it.
      const double child = std::min(0.02, b.width(parent) / 3.0);
      for (std::size_t k = 0; k < children && b.parts() < target; ++k) {
        const Vector3 at = top + Vector3(child * (static_cast<double>(k) - 1.0), 0.0, 0.0);
        const std::size_t c = b.box_on(parent, 1, at, child);
        if (target - b.parts() >= 1 && chance(rng, 0.2))
          b.screw(c, 1, parent, at + Vector3(0, 0, kLevelHeight));
        if (frontier.size() < 40) frontier.emplace_back(c, at + Vector3(0, 0, kLevelHeight));
      }
    }
  }
}

}  // namespace

model::AssemblyData generate_assembly_data(const GeneratorOptions& options) {
  if (options.parts == 0) throw std::invalid_argument("a generated assembly needs parts > 0");
  Rng rng(options.seed);
  Builder b;
  Layout layout(-0.4);
  const std::size_t n = options.parts;
  switch (options.kind) {
    case GeneratedKind::kStacks:
      stacks(b, rng, n, layout);
      break;
    case GeneratedKind::kScrewedGrid:
      screwed_grid(b, rng, n, layout);
      break;
    case GeneratedKind::kTree:
      tree(b, rng, n, layout);
      break;
    case GeneratedKind::kMixed: {
      stacks(b, rng, n / 3, layout);
      screwed_grid(b, rng, n / 3, layout);
      tree(b, rng, n - b.parts(), layout);
      break;
    }
  }
  // Whatever a unit could not use: single boxes lying on the base.
  while (b.parts() < n) b.box_on(b.base(), b.base_top(), layout.next(), 0.05);
  model::AssemblyData data = b.take();
  data.name = fmt::format("generated_{}_{}_{}", static_cast<int>(options.kind), n, options.seed);
  return data;
}

model::Assembly generate_assembly(const GeneratorOptions& options) {
  return model::Assembly(generate_assembly_data(options));
}

}  // namespace maintbot::planning
