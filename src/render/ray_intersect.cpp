// Ray–shape intersection (DepthRenderer::intersect, depth_renderer.hpp): the interval of the
// ray o + t d over which it is inside a box (slabs), a sphere or a finite cylinder (quadrics),
// a capsule (the hull of its cylinder's and end spheres' intervals), or the first crossing of a
// mesh's surface. The renderer casts each pixel's ray with it (its SIMD kernels, for cylinders
// and boxes, with the very same operations: cast_kernel.hpp).
#include "setik/render/depth_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "depth_renderer_internal.hpp"
#include "setik/triangle_mesh.hpp"

namespace setik {

namespace {


bool sphereInterval(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double r, double& t0, double& t1) {
  const double a = d.squaredNorm(), b = o.dot(d), c = o.squaredNorm() - r * r;
  const double disc = b * b - a * c;
  if (disc < 0 || a <= 0) return false;
  const double s = std::sqrt(disc);
  t0 = (-b - s) / a;
  t1 = (-b + s) / a;
  return t1 >= 0;
}

bool cylinderInterval(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double r, double hl,
                      double& t0, double& t1) {
  double s0 = -kInf, s1 = kInf;
  const double a = d.x() * d.x() + d.y() * d.y();
  const double b = o.x() * d.x() + o.y() * d.y();
  const double c = o.x() * o.x() + o.y() * o.y() - r * r;
  if (a < 1e-300) {
    if (c > 0) return false;
  } else {
    const double disc = b * b - a * c;
    if (disc < 0) return false;
    const double s = std::sqrt(disc);
    s0 = (-b - s) / a;
    s1 = (-b + s) / a;
  }
  if (d.z() == 0.0) {
    if (std::abs(o.z()) > hl) return false;
  } else {
    double z0 = (-hl - o.z()) / d.z(), z1 = (hl - o.z()) / d.z();
    if (z0 > z1) std::swap(z0, z1);
    s0 = std::max(s0, z0);
    s1 = std::min(s1, z1);
  }
  if (s0 > s1 || s1 < 0) return false;
  t0 = s0;
  t1 = s1;
  return true;
}
}  // namespace

bool DepthRenderer::intersect(const Shape& shape, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                              double& t_in, double& t_out) {
  switch (shape.type) {
    case ShapeType::Box: {
      double t0 = -kInf, t1 = kInf;
      for (int i = 0; i < 3; ++i) {
        const double h = 0.5 * std::abs(shape.box_size_m[i]);
        if (d[i] == 0.0) {
          if (std::abs(o[i]) > h) return false;
          continue;
        }
        double a = (-h - o[i]) / d[i], b = (h - o[i]) / d[i];
        if (a > b) std::swap(a, b);
        t0 = std::max(t0, a);
        t1 = std::min(t1, b);
        if (t0 > t1) return false;
      }
      if (t1 < 0) return false;
      t_in = t0;
      t_out = t1;
      return true;
    }
    case ShapeType::Sphere: return sphereInterval(o, d, shape.radius_m, t_in, t_out);
    case ShapeType::Cylinder:
      return cylinderInterval(o, d, shape.radius_m, 0.5 * shape.length_m, t_in, t_out);
    case ShapeType::Capsule: {
      // Convex union of the finite cylinder and the two end spheres: the ray's interval is
      // the hull of the pieces' intervals.
      const double hl = 0.5 * shape.length_m;
      double lo = kInf, hi = -kInf, a, b;
      if (cylinderInterval(o, d, shape.radius_m, hl, a, b)) lo = std::min(lo, a), hi = std::max(hi, b);
      const Eigen::Vector3d e(0, 0, hl);
      if (sphereInterval(o - e, d, shape.radius_m, a, b)) lo = std::min(lo, a), hi = std::max(hi, b);
      if (sphereInterval(o + e, d, shape.radius_m, a, b)) lo = std::min(lo, a), hi = std::max(hi, b);
      if (lo > hi) return false;
      t_in = lo;
      t_out = hi;
      return true;
    }
    case ShapeType::Mesh: {
      // Not convex in general: report the first surface crossing as both ends.
      double t;
      if (!shape.mesh->raycast(o, d, 0.0, kInf, t)) return false;
      t_in = t_out = t;
      return true;
    }
  }
  return false;
}

}  // namespace setik
