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

}  // namespace rfekit::crane
