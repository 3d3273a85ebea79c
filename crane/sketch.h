#pragma once
// A drawing of the crane at one instant of a recorded motion, for the report's animation
// (docs/architecture.md): polylines in the plane of motion (x horizontal, y up, in m), each of a
// kind that the renderer styles. Built by CraneDefinition::Sketch from a trajectory row; the
// boom's elastic deflection may be magnified so that a few centimetres show on a 30 m boom.

#include <vector>

#include <Eigen/Core>

namespace rfekit::crane {

struct SketchShape {
  enum class Kind { kStructure, kRope, kLoad, kGround };
  Kind kind = Kind::kStructure;
  std::vector<Eigen::Vector2d> points;  // m; a load is one point (drawn as a block)
};

// A boom of length `length` (m) from `foot` along the unit vector `axis`, drawn as the clamped
// cantilever's static elastic line scaled to the tip's transverse deflection `tip_deflection`
// (m, along the unit `normal`): w(s) = w_T (s/L)^2 (3 - s/L) / 2, at `segments` + 1 points.
inline SketchShape CantileverSketch(const Eigen::Vector2d& foot, const Eigen::Vector2d& axis,
                                    const Eigen::Vector2d& normal, double length,
                                    double tip_deflection, int segments) {
  SketchShape boom{SketchShape::Kind::kStructure, {}};
  for (int i = 0; i <= segments; ++i) {
    const double u = static_cast<double>(i) / segments;
    boom.points.push_back(foot + u * length * axis + tip_deflection * u * u * (3.0 - u) / 2.0 * normal);
  }
  return boom;
}

}  // namespace rfekit::crane
