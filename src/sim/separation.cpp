#include "setik/sim/separation.hpp"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <limits>

#include "setik/error.hpp"
#include "setik/numeric.hpp"

namespace setik::sim {

namespace {


std::shared_ptr<fcl::CollisionGeometryd> geometryOf(const Shape& s) {
  switch (s.type) {
    case ShapeType::Box: return std::make_shared<fcl::Boxd>(s.box_size_m.x(), s.box_size_m.y(), s.box_size_m.z());
    case ShapeType::Sphere: return std::make_shared<fcl::Sphered>(s.radius_m);
    case ShapeType::Cylinder: return std::make_shared<fcl::Cylinderd>(s.radius_m, s.length_m);
    case ShapeType::Capsule: return std::make_shared<fcl::Capsuled>(s.radius_m, s.length_m);
    case ShapeType::Mesh: {
      // The mesh's triangles as an FCL BVH (a surface: a solid inside it is not seen as touching).
      auto m = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
      std::vector<fcl::Vector3d> V;
      V.reserve(s.mesh->vertices().size());
      for (const auto& v : s.mesh->vertices()) V.push_back(v.cast<double>());
      std::vector<fcl::Triangle> T;
      T.reserve(s.mesh->triangles().size());
      for (const auto& t : s.mesh->triangles()) T.emplace_back(t[0], t[1], t[2]);
      m->beginModel(static_cast<int>(T.size()), static_cast<int>(V.size()));
      m->addSubModel(V, T);
      m->endModel();
      return m;
    }
  }
  throw Error("ArmSeparation", "shape", "unsupported shape type");
}

// Radius of a sphere about the shape's centre that contains it [m].
double boundingRadius(const Shape& s) {
  switch (s.type) {
    case ShapeType::Box: return 0.5 * s.box_size_m.norm();
    case ShapeType::Sphere: return s.radius_m;
    case ShapeType::Cylinder: return std::hypot(s.radius_m, 0.5 * s.length_m);
    case ShapeType::Capsule: return s.radius_m + 0.5 * s.length_m;
    case ShapeType::Mesh: {  // about the mesh frame's origin, which stands for its centre here
      double r = 0;
      for (const auto& v : s.mesh->vertices()) r = std::max(r, static_cast<double>(v.norm()));
      return r;
    }
  }
  return kInf;
}

fcl::Transform3d toFcl(const Eigen::Isometry3d& X) {
  fcl::Transform3d T = fcl::Transform3d::Identity();
  T.linear() = X.linear();
  T.translation() = X.translation();
  return T;
}

Separation exact(const fcl::CollisionGeometryd& ga, const Eigen::Isometry3d& Xa, const fcl::CollisionGeometryd& gb,
                 const Eigen::Isometry3d& Xb) {
  fcl::DistanceRequestd request(/*enable_nearest_points=*/true);
  request.gjk_solver_type = fcl::GST_INDEP;
  fcl::DistanceResultd result;
  fcl::distance(&ga, toFcl(Xa), &gb, toFcl(Xb), request, result);
  Separation s;
  s.distance_m = std::max(0.0, result.min_distance);
  s.p_B_arm = result.nearest_points[0];
  s.p_B_other = result.nearest_points[1];
  if (s.distance_m > 0.0) return s;
  // Touching or interpenetrating: the distance query's points are not meaningful; a contact
  // point of the collision query stands for both.
  fcl::CollisionRequestd creq(/*num_max_contacts=*/1, /*enable_contact=*/true);
  creq.gjk_solver_type = fcl::GST_INDEP;
  fcl::CollisionResultd cres;
  fcl::collide(&ga, toFcl(Xa), &gb, toFcl(Xb), creq, cres);
  if (cres.numContacts() > 0) s.p_B_arm = s.p_B_other = cres.getContact(0).pos;
  return s;
}

}  // namespace

struct ArmSeparation::Impl {
  struct ArmShape {
    int link;
    Eigen::Isometry3d X_link_shape;
    double radius_m;
    std::shared_ptr<fcl::CollisionGeometryd> geometry;
  };
  std::vector<ArmShape> arm;
};

ArmSeparation::ArmSeparation(RobotModelPtr model, bool moving_links_only) : impl_(std::make_unique<Impl>()) {
  int first = 0;
  if (moving_links_only) {
    first = model->numLinks();
    for (int i = 0; i < model->numLinks(); ++i)
      if (model->link(i).joint_index >= 0) {
        first = i;
        break;
      }
  }
  for (int i = first; i < model->numLinks(); ++i)
    for (const Shape& s : model->link(i).collision)
      impl_->arm.push_back({i, s.X_parent_shape, boundingRadius(s), geometryOf(s)});
}

ArmSeparation::~ArmSeparation() = default;
ArmSeparation::ArmSeparation(ArmSeparation&&) noexcept = default;
ArmSeparation& ArmSeparation::operator=(ArmSeparation&&) noexcept = default;
int ArmSeparation::numArmShapes() const { return static_cast<int>(impl_->arm.size()); }

Separation ArmSeparation::compute(const Kinematics& kin, std::span<const Shape> solids) const {
  struct Pair {
    double lower_bound_m;
    std::size_t arm, other;
  };
  std::vector<Eigen::Isometry3d> X_arm(impl_->arm.size());
  for (std::size_t a = 0; a < impl_->arm.size(); ++a)
    X_arm[a] = kin.X_B_link(impl_->arm[a].link) * impl_->arm[a].X_link_shape;
  std::vector<Pair> pairs;
  pairs.reserve(impl_->arm.size() * solids.size());
  for (std::size_t o = 0; o < solids.size(); ++o) {
    const Eigen::Vector3d c = solids[o].X_parent_shape.translation();
    const double r = boundingRadius(solids[o]);
    for (std::size_t a = 0; a < impl_->arm.size(); ++a)
      pairs.push_back({(X_arm[a].translation() - c).norm() - r - impl_->arm[a].radius_m, a, o});
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& x, const Pair& y) { return x.lower_bound_m < y.lower_bound_m; });
  Separation best;
  best.distance_m = kInf;
  std::vector<std::shared_ptr<fcl::CollisionGeometryd>> other_geometry(solids.size());
  for (const Pair& p : pairs) {
    if (p.lower_bound_m >= best.distance_m) break;  // no later pair can be closer
    auto& g = other_geometry[p.other];
    if (!g) g = geometryOf(solids[p.other]);
    Separation s = exact(*impl_->arm[p.arm].geometry, X_arm[p.arm], *g, solids[p.other].X_parent_shape);
    if (s.distance_m < best.distance_m) {
      best = s;
      best.arm_link = impl_->arm[p.arm].link;
      best.other = static_cast<int>(p.other);
    }
  }
  return best;
}

Separation shapeSeparation(const Shape& a, const Shape& b) {
  return exact(*geometryOf(a), a.X_parent_shape, *geometryOf(b), b.X_parent_shape);
}

}  // namespace setik::sim
