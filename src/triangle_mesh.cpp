#include "setik/triangle_mesh.hpp"

#include <embree3/rtcore.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <unordered_map>

#include "setik/error.hpp"
#include "setik/numeric.hpp"

namespace setik {

namespace {


// One Embree device for the process, created on first use (thread-safe static).
RTCDevice device() {
  static RTCDevice d = [] {
    RTCDevice dev = rtcNewDevice("threads=1");
    if (!dev) throw Error("Embree", "device", "rtcNewDevice failed (error " + std::to_string(rtcGetDeviceError(nullptr)) + ")");
    return dev;
  }();
  return d;
}

// Closest point of triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5).
Eigen::Vector3d closestOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                  const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

struct ClosestQuery {
  const TriangleMesh* mesh;
  Eigen::Vector3d p;
  Eigen::Vector3d best;
  double best_d = kInf;
};

bool closestPointCallback(RTCPointQueryFunctionArguments* args) {
  auto* q = static_cast<ClosestQuery*>(args->userPtr);
  const auto& tri = q->mesh->triangles()[args->primID];
  const auto& V = q->mesh->vertices();
  const Eigen::Vector3d c = closestOnTriangle(q->p, V[tri[0]].cast<double>(), V[tri[1]].cast<double>(),
                                              V[tri[2]].cast<double>());
  const double d = (c - q->p).norm();
  if (d < q->best_d) {
    q->best_d = d;
    q->best = c;
    args->query->radius = static_cast<float>(d);
    return true;  // the query domain shrank
  }
  return false;
}

}  // namespace

struct TriangleMesh::Bvh {
  RTCScene scene = nullptr;
  ~Bvh() {
    if (scene) rtcReleaseScene(scene);
  }
};

TriangleMesh::~TriangleMesh() = default;

TriangleMeshPtr TriangleMesh::create(std::vector<Eigen::Vector3f> vertices, std::vector<Triangle> triangles,
                                     std::string source) {
  if (triangles.empty()) throw Error(source, "mesh", "has no triangles");
  for (const auto& v : vertices)
    if (!v.allFinite()) throw Error(source, "mesh", "has a vertex that is not finite");
  for (const auto& t : triangles)
    for (std::uint32_t i : t)
      if (i >= vertices.size())
        throw Error(source, "mesh", "triangle index " + std::to_string(i) + " is out of range (" +
                                        std::to_string(vertices.size()) + " vertices)");
  std::shared_ptr<TriangleMesh> m(new TriangleMesh());
  m->vertices_ = std::move(vertices);
  m->triangles_ = std::move(triangles);
  m->source_ = std::move(source);
  m->lo_ = Eigen::Vector3d::Constant(kInf);
  m->hi_ = Eigen::Vector3d::Constant(-kInf);
  for (const auto& t : m->triangles_)
    for (std::uint32_t i : t) {
      m->lo_ = m->lo_.cwiseMin(m->vertices_[i].cast<double>());
      m->hi_ = m->hi_.cwiseMax(m->vertices_[i].cast<double>());
    }

  m->bvh_ = std::make_unique<Bvh>();
  RTCDevice dev = device();
  m->bvh_->scene = rtcNewScene(dev);
  rtcSetSceneBuildQuality(m->bvh_->scene, RTC_BUILD_QUALITY_HIGH);
  rtcSetSceneFlags(m->bvh_->scene, RTC_SCENE_FLAG_ROBUST);
  RTCGeometry g = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_TRIANGLE);
  // Embree allocates (and pads) its own buffers; the mesh keeps its copy for other users.
  auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                          3 * sizeof(float), m->vertices_.size()));
  for (std::size_t i = 0; i < m->vertices_.size(); ++i)
    for (int k = 0; k < 3; ++k) vb[3 * i + k] = m->vertices_[i][k];
  auto* ib = static_cast<std::uint32_t*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                  3 * sizeof(std::uint32_t), m->triangles_.size()));
  for (std::size_t i = 0; i < m->triangles_.size(); ++i)
    for (int k = 0; k < 3; ++k) ib[3 * i + k] = m->triangles_[i][k];
  rtcCommitGeometry(g);
  rtcAttachGeometry(m->bvh_->scene, g);
  rtcReleaseGeometry(g);
  rtcCommitScene(m->bvh_->scene);
  if (rtcGetDeviceError(dev) != RTC_ERROR_NONE) throw Error(m->source_, "mesh", "Embree could not build its BVH");
  return m;
}

bool TriangleMesh::raycast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min, double t_max,
                           double& t_hit) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh;
  rh.ray.org_x = static_cast<float>(o.x());
  rh.ray.org_y = static_cast<float>(o.y());
  rh.ray.org_z = static_cast<float>(o.z());
  rh.ray.dir_x = static_cast<float>(d.x());
  rh.ray.dir_y = static_cast<float>(d.y());
  rh.ray.dir_z = static_cast<float>(d.z());
  rh.ray.tnear = static_cast<float>(std::max(0.0, t_min));
  rh.ray.tfar = std::isfinite(t_max) ? static_cast<float>(t_max) : std::numeric_limits<float>::infinity();
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.flags = 0;
  rh.ray.time = 0.0f;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(bvh_->scene, &ctx, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
  t_hit = rh.ray.tfar;
  return true;
}

double TriangleMesh::surfaceDistance(const Eigen::Vector3d& p, Eigen::Vector3d* closest) const {
  ClosestQuery q{this, p, p};
  RTCPointQuery query;
  query.x = static_cast<float>(p.x());
  query.y = static_cast<float>(p.y());
  query.z = static_cast<float>(p.z());
  query.time = 0.0f;
  query.radius = std::numeric_limits<float>::infinity();
  RTCPointQueryContext ctx;
  rtcInitPointQueryContext(&ctx);
  rtcPointQuery(bvh_->scene, &query, &ctx, closestPointCallback, &q);
  if (closest) *closest = q.best;
  return q.best_d;
}

bool TriangleMesh::contains(const Eigen::Vector3d& p) const {
  // Directions chosen off the coordinate axes so that rays rarely graze edges of CAD meshes.
  const Eigen::Vector3d dirs[3] = {Eigen::Vector3d(0.5773, 0.5774, 0.5775).normalized(),
                                   Eigen::Vector3d(-0.6123, 0.3536, -0.7071).normalized(),
                                   Eigen::Vector3d(0.2673, -0.8018, 0.5345).normalized()};
  int inside_votes = 0;
  for (const auto& d : dirs) {
    int crossings = 0;
    double t0 = 0.0, t;
    while (crossings < 100000 && raycast(p, d, t0, kInf, t)) {
      ++crossings;
      t0 = t * (1 + 1e-6) + 1e-7;  // past this crossing (float precision)
    }
    inside_votes += crossings % 2;
  }
  return inside_votes >= 2;
}

double TriangleMesh::signedVolume() const {
  double v = 0;
  for (const auto& t : triangles_)
    v += vertices_[t[0]].cast<double>().dot(vertices_[t[1]].cast<double>().cross(vertices_[t[2]].cast<double>()));
  return v / 6.0;
}

TriangleMeshPtr TriangleMesh::inflated(double scale, double padding_m) const {
  if (!(scale > 0) || !std::isfinite(scale) || !(padding_m >= 0) || !std::isfinite(padding_m))
    throw Error(source_, "inflated", "scale must be positive and padding >= 0, both finite");
  // Weld coincident vertices (STL files repeat every vertex per triangle) so that moving a
  // vertex keeps its triangles connected.
  const Eigen::Vector3d c = centre();
  struct KeyHash {
    std::size_t operator()(const std::array<std::int64_t, 3>& k) const {
      return std::hash<std::int64_t>()(k[0] * 73856093 ^ k[1] * 19349663 ^ k[2] * 83492791);
    }
  };
  std::unordered_map<std::array<std::int64_t, 3>, std::uint32_t, KeyHash> index_of;
  std::vector<Eigen::Vector3d> pos;
  std::vector<std::uint32_t> welded(vertices_.size());
  for (std::size_t i = 0; i < vertices_.size(); ++i) {
    const Eigen::Vector3d v = vertices_[i].cast<double>();
    const std::array<std::int64_t, 3> key{std::llround(v.x() * 1e7), std::llround(v.y() * 1e7), std::llround(v.z() * 1e7)};
    auto [it, fresh] = index_of.emplace(key, static_cast<std::uint32_t>(pos.size()));
    if (fresh) pos.push_back(c + scale * (v - c));
    welded[i] = it->second;
  }
  std::vector<Triangle> tris;
  tris.reserve(triangles_.size());
  for (const auto& t : triangles_) tris.push_back({welded[t[0]], welded[t[1]], welded[t[2]]});

  std::vector<Eigen::Vector3d> face_n(tris.size(), Eigen::Vector3d::Zero());
  std::vector<Eigen::Vector3d> sum_n(pos.size(), Eigen::Vector3d::Zero());
  for (std::size_t f = 0; f < tris.size(); ++f) {
    const auto& t = tris[f];
    const Eigen::Vector3d n = (pos[t[1]] - pos[t[0]]).cross(pos[t[2]] - pos[t[0]]);
    if (n.norm() < 1e-14) continue;  // degenerate triangle: no direction of its own
    face_n[f] = n.normalized();
    // Angle-weighted: a face counts by the angle it spans at the vertex, whatever its
    // triangulation (a box corner's direction is then its diagonal).
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d e1 = pos[t[(k + 1) % 3]] - pos[t[k]], e2 = pos[t[(k + 2) % 3]] - pos[t[k]];
      const double angle = std::atan2(e1.cross(e2).norm(), e1.dot(e2));
      sum_n[t[k]] += angle * face_n[f];
    }
  }
  std::vector<double> min_cos(pos.size(), 1.0);
  std::vector<Eigen::Vector3d> dir(pos.size(), Eigen::Vector3d::Zero());
  for (std::size_t i = 0; i < pos.size(); ++i)
    if (sum_n[i].norm() > 1e-12) dir[i] = sum_n[i].normalized();
  for (std::size_t f = 0; f < tris.size(); ++f) {
    if (face_n[f].isZero()) continue;
    for (std::uint32_t i : tris[f]) min_cos[i] = std::min(min_cos[i], dir[i].dot(face_n[f]));
  }
  std::vector<Eigen::Vector3f> out(pos.size());
  for (std::size_t i = 0; i < pos.size(); ++i) {
    const double k = std::max(min_cos[i], 0.2);
    out[i] = (pos[i] + dir[i] * (padding_m / k)).cast<float>();
  }
  return create(std::move(out), std::move(tris), source_);
}

}  // namespace setik
