// Surface samples and distances of the model's primitive shapes (model::Shape: a box of full size
// box_size, or a cylinder of radius and length along z, both centred on the component frame C).
#pragma once

#include <vector>

#include "maintbot/core/pose.hpp"
#include "maintbot/model/assembly.hpp"

namespace maintbot::perception {

struct SurfaceSamples {
  std::vector<Vector3> points_C;
  std::vector<Vector3> normals_C;  // outward unit normals
};

// Points on every face on a grid of about `spacing` (m), each with its face's outward normal.
[[nodiscard]] SurfaceSamples sample_surface(const model::Shape& shape, double spacing);

// Unsigned distance from p_C to the shape's surface (inside points too).
[[nodiscard]] double distance_to_surface(const model::Shape& shape, const Vector3& p_C);

// True when p_C lies inside the shape, deeper than `depth` (m) below its surface.
[[nodiscard]] bool buried(const model::Shape& shape, const Vector3& p_C, double depth);

// Surface area (m^2) and volume (m^3).
[[nodiscard]] double surface_area(const model::Shape& shape);
[[nodiscard]] double volume(const model::Shape& shape);
// Radius of the sphere about C's origin that encloses the shape.
[[nodiscard]] double bounding_radius(const model::Shape& shape);

}  // namespace maintbot::perception
