// Masks that limit where a grid exists: a box, sphere, ellipsoid or cylinder, 1 inside, fading
// to 0 over `falloff` world units outside, so edges are soft, not clipped. Multiply a density
// by one in expr (`cloud * ball`); the bounds let the baker skip everything outside.

#include <algorithm>
#include <cmath>

#include "field/param_builders.h"
#include "field/registry.h"

namespace vdbake::field {
namespace {

enum class Shape { kBox, kSphere, kEllipsoid, kCylinder };

struct ShapeParams {
  Shape shape;
  Vec3 center, size;  ///< size: half extents (box), radii (ellipsoid); size[0] the radius otherwise
  double halfHeight;  ///< cylinder
  int axis;           ///< cylinder
  double falloff;
};

/// A 1-Lipschitz signed distance (exact for box, sphere and cylinder; for the ellipsoid the
/// scaled radial distance, which is still 1-Lipschitz), negative inside.
double signedDistance(const ShapeParams& s, double x, double y, double z) {
  const double q[3] = {x - s.center[0], y - s.center[1], z - s.center[2]};
  switch (s.shape) {
    case Shape::kSphere: return std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]) - s.size[0];
    case Shape::kEllipsoid: {
      double k = 0;
      for (int a = 0; a < 3; ++a) k += (q[a] / s.size[a]) * (q[a] / s.size[a]);
      return (std::sqrt(k) - 1.0) * std::min({s.size[0], s.size[1], s.size[2]});
    }
    case Shape::kBox: {
      double outside = 0, inside = -1e300;
      for (int a = 0; a < 3; ++a) {
        const double d = std::fabs(q[a]) - s.size[a];
        outside += std::max(d, 0.0) * std::max(d, 0.0);
        inside = std::max(inside, d);
      }
      return std::sqrt(outside) + std::min(inside, 0.0);
    }
    case Shape::kCylinder: {
      const int u = (s.axis + 1) % 3, v = (s.axis + 2) % 3;
      const double radial = std::sqrt(q[u] * q[u] + q[v] * q[v]) - s.size[0];
      const double along = std::fabs(q[s.axis]) - s.halfHeight;
      const double ro = std::max(radial, 0.0), ao = std::max(along, 0.0);
      return std::sqrt(ro * ro + ao * ao) + std::min(std::max(radial, along), 0.0);
    }
  }
  return 0;
}

/// 1 inside, 1 - smoothstep(0, falloff, d) outside: decreasing in d.
double maskOf(double d, double falloff) {
  if (d <= 0) return 1.0;
  if (falloff <= 0 || d >= falloff) return 0.0;
  const double t = d / falloff;
  return 1.0 - t * t * (3.0 - 2.0 * t);
}

class ShapeNode final : public FieldNode {
 public:
  explicit ShapeNode(ShapeParams s) : mS(s) {}
  void evaluate(const BlockContext& ctx, double* out) const override {
    const BlockPositions& p = ctx.positions();
    for (size_t i = 0; i < kBlockSize; ++i) out[i] = maskOf(signedDistance(mS, p.x[i], p.y[i], p.z[i]), mS.falloff);
  }
  /// The distance is 1-Lipschitz: over the box it lies within its centre value +- the half
  /// diagonal, and the mask decreases with distance.
  Interval bounds(const BoundsContext& box) const override {
    double c[3], half2 = 0;
    for (int a = 0; a < 3; ++a) {
      c[a] = 0.5 * (box.lo[a] + box.hi[a]);
      half2 += 0.25 * (box.hi[a] - box.lo[a]) * (box.hi[a] - box.lo[a]);
    }
    const double d = signedDistance(mS, c[0], c[1], c[2]), r = std::sqrt(half2);
    return {maskOf(d + r, mS.falloff), maskOf(d - r, mS.falloff)};
  }

 private:
  ShapeParams mS;
};

}  // namespace

void registerShapeKinds(std::vector<NodeKind>& kinds) {
  NodeKind k;
  k.name = "shape";
  k.doc = "A mask: 1 inside a box, sphere, ellipsoid or cylinder, fading to 0 over `falloff` outside.";
  k.range = "[0, 1]";
  k.params = {choiceParam("shape", "sphere", {"box", "sphere", "ellipsoid", "cylinder"}, "the solid"),
              vec3Param("center", {0, 0, 0}, -1e15, 1e15, "centre (world)"),
              floatParam("radius", 0.5, 0.0, 1e15, "sphere and cylinder radius"),
              vec3Param("size", {0.5, 0.5, 0.5}, 1e-12, 1e15, "box half extents, or ellipsoid radii"),
              floatParam("half_height", 0.5, 0.0, 1e15, "cylinder half height along its axis"),
              choiceParam("axis", "z", {"x", "y", "z"}, "cylinder axis"),
              floatParam("falloff", 0.05, 0.0, 1e15, "width of the soft edge outside the solid (0: hard)")};
  k.factory = [](const ParamValues& v, const BuildContext&) {
    const std::string& s = v.string("shape");
    ShapeParams p;
    p.shape = s == "box" ? Shape::kBox : s == "ellipsoid" ? Shape::kEllipsoid : s == "cylinder" ? Shape::kCylinder : Shape::kSphere;
    p.center = v.vec3("center");
    p.size = v.vec3("size");
    if (p.shape == Shape::kSphere || p.shape == Shape::kCylinder) p.size[0] = v.number("radius");
    p.halfHeight = v.number("half_height");
    p.axis = axisIndex(v.string("axis"));
    p.falloff = v.number("falloff");
    return std::make_unique<ShapeNode>(p);
  };
  kinds.push_back(std::move(k));
}

}  // namespace vdbake::field
