#include "maintbot/perception/shape_surface.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace maintbot::perception {
namespace {

// n >= 1 cells of about `spacing` over `extent`, sampled at the cell centres.
int cells(double extent, double spacing) {
  return std::max(1, static_cast<int>(std::ceil(extent / spacing)));
}

void add(SurfaceSamples& s, const Vector3& p, const Vector3& n) {
  s.points_C.push_back(p);
  s.normals_C.push_back(n);
}

}  // namespace

SurfaceSamples sample_surface(const model::Shape& shape, double spacing) {
  SurfaceSamples s;
  if (shape.type == model::ShapeType::kBox) {
    const Vector3 h = 0.5 * shape.box_size;
    for (int axis = 0; axis < 3; ++axis) {
      const int a = (axis + 1) % 3;
      const int b = (axis + 2) % 3;
      const int na = cells(shape.box_size[a], spacing);
      const int nb = cells(shape.box_size[b], spacing);
      for (const double sign : {1.0, -1.0}) {
        Vector3 n = Vector3::Zero();
        n[axis] = sign;
        for (int i = 0; i < na; ++i) {
          for (int j = 0; j < nb; ++j) {
            Vector3 p;
            p[axis] = sign * h[axis];
            p[a] = -h[a] + (i + 0.5) * shape.box_size[a] / na;
            p[b] = -h[b] + (j + 0.5) * shape.box_size[b] / nb;
            add(s, p, n);
          }
        }
      }
    }
    return s;
  }
  const double r = shape.radius;
  const double half = 0.5 * shape.length;
  // Caps: rings of about `spacing` apart, each ring with points about `spacing` apart.
  const int rings = cells(r, spacing);
  for (const double sign : {1.0, -1.0}) {
    for (int k = 0; k < rings; ++k) {
      const double rho = (k + 0.5) * r / rings;
      const int around = cells(2.0 * std::numbers::pi * rho, spacing);
      for (int i = 0; i < around; ++i) {
        const double phi = 2.0 * std::numbers::pi * (i + 0.5) / around;
        add(s, Vector3(rho * std::cos(phi), rho * std::sin(phi), sign * half),
            Vector3(0.0, 0.0, sign));
      }
    }
  }
  const int around = cells(2.0 * std::numbers::pi * r, spacing);
  const int along = cells(shape.length, spacing);
  for (int i = 0; i < around; ++i) {
    const double phi = 2.0 * std::numbers::pi * (i + 0.5) / around;
    const Vector3 radial(std::cos(phi), std::sin(phi), 0.0);
    for (int j = 0; j < along; ++j) {
      add(s, r * radial + Vector3(0.0, 0.0, -half + (j + 0.5) * shape.length / along), radial);
    }
  }
  return s;
}

double distance_to_surface(const model::Shape& shape, const Vector3& p_C) {
  if (shape.type == model::ShapeType::kBox) {
    const Vector3 q = p_C.cwiseAbs() - 0.5 * shape.box_size;
    const double outside = q.cwiseMax(0.0).norm();
    return outside > 0.0 ? outside : -q.maxCoeff();
  }
  const double radial = p_C.head<2>().norm() - shape.radius;
  const double axial = std::abs(p_C.z()) - 0.5 * shape.length;
  const double outside = Eigen::Vector2d(std::max(radial, 0.0), std::max(axial, 0.0)).norm();
  return outside > 0.0 ? outside : -std::max(radial, axial);
}

bool buried(const model::Shape& shape, const Vector3& p_C, double depth) {
  if (shape.type == model::ShapeType::kBox) {
    return ((0.5 * shape.box_size - p_C.cwiseAbs()).array() > depth).all();
  }
  return shape.radius - p_C.head<2>().norm() > depth &&
         0.5 * shape.length - std::abs(p_C.z()) > depth;
}

double surface_area(const model::Shape& shape) {
  if (shape.type == model::ShapeType::kBox) {
    const Vector3& a = shape.box_size;
    return 2.0 * (a.x() * a.y() + a.y() * a.z() + a.x() * a.z());
  }
  return 2.0 * std::numbers::pi * shape.radius * (shape.radius + shape.length);
}

double volume(const model::Shape& shape) {
  if (shape.type == model::ShapeType::kBox) return shape.box_size.prod();
  return std::numbers::pi * shape.radius * shape.radius * shape.length;
}

double bounding_radius(const model::Shape& shape) {
  if (shape.type == model::ShapeType::kBox) return 0.5 * shape.box_size.norm();
  return std::hypot(shape.radius, 0.5 * shape.length);
}

}  // namespace maintbot::perception
