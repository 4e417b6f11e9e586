#include "setik/shape.hpp"

namespace setik {

Shape Shape::box(const Eigen::Vector3d& size_m, const Eigen::Isometry3d& X) {
  Shape s;
  s.type = ShapeType::Box;
  s.box_size_m = size_m;
  s.X_parent_shape = X;
  return s;
}

Shape Shape::sphere(double radius_m, const Eigen::Isometry3d& X) {
  Shape s;
  s.type = ShapeType::Sphere;
  s.radius_m = radius_m;
  s.X_parent_shape = X;
  return s;
}

Shape Shape::cylinder(double radius_m, double length_m, const Eigen::Isometry3d& X) {
  Shape s;
  s.type = ShapeType::Cylinder;
  s.radius_m = radius_m;
  s.length_m = length_m;
  s.X_parent_shape = X;
  return s;
}

Shape Shape::capsule(double radius_m, double length_m, const Eigen::Isometry3d& X) {
  Shape s = cylinder(radius_m, length_m, X);
  s.type = ShapeType::Capsule;
  return s;
}

Shape Shape::inflated(double scale, double padding_m) const {
  Shape s = *this;
  s.box_size_m = box_size_m * scale + Eigen::Vector3d::Constant(2.0 * padding_m);
  s.radius_m = radius_m * scale + padding_m;
  // A capsule's padding is carried by its radius; a cylinder grows at both flat ends too.
  s.length_m = length_m * scale + (type == ShapeType::Cylinder ? 2.0 * padding_m : 0.0);
  return s;
}

}  // namespace setik
