#include "setik/render/depth_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <numbers>
#include <thread>

#include "cast_kernel.hpp"
#include "setik/error.hpp"
#include "setik/simd.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#define SETIK_RENDER_SSE2 1
#else
#define SETIK_RENDER_SSE2 0
#endif

namespace setik {

namespace {
using render_detail::CastConstants;
using render_detail::CastImage;
using CastRectFn = void (*)(const CastConstants&, const CastImage&, int, int, int, int);

#if SETIK_RENDER_SSE2
struct Sse2Ops {
  using V = __m128d;
  using M = __m128d;
  static constexpr int N = 2;
  static V set1(double x) { return _mm_set1_pd(x); }
  static V load(const double* p) { return _mm_loadu_pd(p); }
  static V loadPartial(const double* p, int) { return _mm_load_sd(p); }
  static V add(V a, V b) { return _mm_add_pd(a, b); }
  static V sub(V a, V b) { return _mm_sub_pd(a, b); }
  static V mul(V a, V b) { return _mm_mul_pd(a, b); }
  static V div(V a, V b) { return _mm_div_pd(a, b); }
  static V sqrt(V a) { return _mm_sqrt_pd(a); }
  static M lt(V a, V b) { return _mm_cmplt_pd(a, b); }
  static M gt(V a, V b) { return _mm_cmpgt_pd(a, b); }
  static M ge(V a, V b) { return _mm_cmpge_pd(a, b); }
  static M eq(V a, V b) { return _mm_cmpeq_pd(a, b); }
  static M unord(V a, V b) { return _mm_cmpunord_pd(a, b); }
  static M none() { return _mm_setzero_pd(); }
  static M mor(M a, M b) { return _mm_or_pd(a, b); }
  static M mnot(M a) { return _mm_xor_pd(a, _mm_castsi128_pd(_mm_set1_epi32(-1))); }
  static M mandnot(M a, M b) { return _mm_andnot_pd(a, b); }
  static V select(M m, V p, V q) { return _mm_or_pd(_mm_and_pd(m, p), _mm_andnot_pd(m, q)); }
  static int bits(M m) { return _mm_movemask_pd(m); }
  static void storeFloats(float* z, V t) { _mm_storel_pi(reinterpret_cast<__m64*>(z), _mm_cvtpd_ps(t)); }
};
void castRectSse2(const CastConstants& k, const CastImage& image, int ua, int ub, int va, int vend) {
  render_detail::castRect<Sse2Ops>(k, image, ua, ub, va, vend);
}
#endif

// The rectangle cast of `level` (nullptr: none, cast one ray at a time).
CastRectFn castRectFor([[maybe_unused]] SimdLevel level) {
#if defined(SETIK_X86_DISPATCH)
  if (level == SimdLevel::Avx512) return render_detail::castRectAvx512;
  if (level == SimdLevel::Avx) return render_detail::castRectAvx;
#endif
#if SETIK_RENDER_SSE2
  return castRectSse2;
#else
  return nullptr;
#endif
}

constexpr double kInf = std::numeric_limits<double>::infinity();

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

// Culling of primitives by pixel tiles: every solid primitive lies inside a chain of balls
// (boundingBalls), and a tile's pixel rays lie inside a cone (TileCone); a tile whose cone
// misses every ball cannot hit the primitive and is skipped. Exact: a skipped pixel would
// have missed, so the image is the one without culling.
constexpr int kTile = 8;       // tile side [pixels]
constexpr int kMaxBalls = 12;  // balls per primitive

struct DepthRenderer::TileCone {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // unit
  double cos_a = -1, sin_a = 0;                     // half-angle of the cone (cos_a = -1: any)
  bool empty = false;                               // no pixel of the tile has a ray
};

struct DepthRenderer::Primitive {
  bool plane = false;
  Shape shape;
  Eigen::Isometry3d X_CS = Eigen::Isometry3d::Identity();
  Plane plane_C;
  Rect rect{0, -1, 0, -1};
  int id = -1;
  // Bounding balls in the camera frame, as directions and angular radii seen from the camera
  // centre; n_balls = 0: no culling (meshes, or the camera inside a ball).
  int n_balls = 0;
  Eigen::Vector3d ball_dir[kMaxBalls];
  double ball_cos[kMaxBalls], ball_sin[kMaxBalls];
};

namespace {
// Balls covering a solid primitive: the shape lies in a cylinder of radius R about a segment
// of half-length hl (a capsule in the cylinder over its caps, a box in the cylinder about its
// longest axis); n balls of radius sqrt(R² + (s/2)²) centred on the n pieces of length s of
// the segment cover that cylinder. Returns false when the camera centre is inside a ball.
bool boundingBalls(const Shape& shape, const Eigen::Isometry3d& X_CS, int& n, Eigen::Vector3d* dir, double* cos_b,
                   double* sin_b) {
  n = 0;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double hl = 0, R = 0;
  switch (shape.type) {
    case ShapeType::Sphere: R = shape.radius_m; break;
    case ShapeType::Cylinder: hl = 0.5 * shape.length_m, R = shape.radius_m; break;
    case ShapeType::Capsule: hl = 0.5 * shape.length_m + shape.radius_m, R = shape.radius_m; break;
    case ShapeType::Box: {
      const Eigen::Vector3d a = shape.box_size_m.cwiseAbs();
      int i;
      a.maxCoeff(&i);
      axis = Eigen::Vector3d::Unit(i);
      hl = 0.5 * a[i];
      R = 0.5 * std::sqrt(a.squaredNorm() - a[i] * a[i]);
      break;
    }
    case ShapeType::Mesh: return false;
  }
  hl = std::abs(hl), R = std::abs(R);
  if (!std::isfinite(hl) || !std::isfinite(R)) return false;
  const int count = hl > 0 ? std::clamp(static_cast<int>(std::ceil(2 * hl / std::max(R, 1e-12))), 1, kMaxBalls) : 1;
  const double s = 2 * hl / count;
  const double rb = std::sqrt(R * R + 0.25 * s * s) * (1 + 1e-9) + 1e-12;
  for (int k = 0; k < count; ++k) {
    const Eigen::Vector3d c = X_CS * ((-hl + (k + 0.5) * s) * axis);
    const double dist = c.norm();
    if (!(dist > rb * (1 + 1e-9))) return false;
    dir[k] = c / dist;
    sin_b[k] = rb / dist;
    cos_b[k] = std::sqrt(1 - sin_b[k] * sin_b[k]);
  }
  n = count;
  return true;
}
}  // namespace

// One persistent helper thread: finish() hands it a row range and waits for it.
struct DepthRenderer::Worker {
  std::mutex m;
  std::condition_variable cv;
  int v_begin = 0, v_end = 0;
  unsigned long job = 0, done = 0;
  bool stop = false;
  std::thread thread;
};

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

DepthRenderer::DepthRenderer(const CameraModel& camera, RenderOptions options)
    : camera_(camera), options_(options) {
  if (!(options_.near_clip_m > 0) || !std::isfinite(options_.near_clip_m))
    throw Error("RenderOptions", "near_clip_m", "must be positive and finite");
  if (!(options_.min_range_m >= 0) || !(options_.max_range_m > options_.min_range_m))
    throw Error("RenderOptions", "min_range_m/max_range_m", "need 0 <= min_range_m < max_range_m");
  if (options_.threads != 1 && options_.threads != 2)
    throw Error("RenderOptions", "threads", "must be 1 or 2, got " + std::to_string(options_.threads));
  if (options_.max_primitives < 1) throw Error("RenderOptions", "max_primitives", "must be positive");
  depth_.resize(camera_.width(), camera_.height(), 0.0f);
  if (options_.labels) labels_.resize(camera_.width(), camera_.height(), -1);
  // The cone of each tile's pixel rays: axis = mean unit ray, half-angle = the largest angle
  // of a ray to it (plus a margin for rounding).
  tiles_x_ = (camera_.width() + kTile - 1) / kTile;
  const int tiles_y = (camera_.height() + kTile - 1) / kTile;
  tiles_.resize(static_cast<std::size_t>(tiles_x_) * tiles_y);
  for (int ty = 0; ty < tiles_y; ++ty)
    for (int tx = 0; tx < tiles_x_; ++tx) {
      TileCone& c = tiles_[static_cast<std::size_t>(ty) * tiles_x_ + tx];
      const int ue = std::min(camera_.width(), (tx + 1) * kTile), ve = std::min(camera_.height(), (ty + 1) * kTile);
      auto unitRay = [&](int u, int v) { return Eigen::Vector3d(camera_.rayX(u, v), camera_.rayY(u, v), 1.0).normalized(); };
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (int v = ty * kTile; v < ve; ++v)
        for (int u = tx * kTile; u < ue; ++u)
          if (!std::isnan(camera_.rayX(u, v))) sum += unitRay(u, v);
      if (sum.norm() == 0) {
        c.empty = true;
        continue;
      }
      c.axis = sum.normalized();
      double cos_min = 1;
      for (int v = ty * kTile; v < ve; ++v)
        for (int u = tx * kTile; u < ue; ++u)
          if (!std::isnan(camera_.rayX(u, v))) cos_min = std::min(cos_min, c.axis.dot(unitRay(u, v)));
      const double a = std::acos(std::clamp(cos_min, -1.0, 1.0)) + 1e-9;
      if (a < std::numbers::pi / 2) c.cos_a = std::cos(a), c.sin_a = std::sin(a);  // else: any direction
    }
  previous_ = {0, camera_.width() - 1, 0, camera_.height() - 1};
  if (options_.threads == 2) {
    primitives_.reserve(static_cast<std::size_t>(options_.max_primitives));
    worker_ = std::make_unique<Worker>();
    worker_->thread = std::thread([this] {
      Worker& w = *worker_;
      unsigned long seen = 0;
      for (;;) {
        int b, e;
        {
          std::unique_lock<std::mutex> lock(w.m);
          w.cv.wait(lock, [&] { return w.stop || w.job != seen; });
          if (w.stop) return;
          seen = w.job;
          b = w.v_begin;
          e = w.v_end;
        }
        rasterizeRows(b, e);
        {
          std::lock_guard<std::mutex> lock(w.m);
          w.done = seen;
        }
        w.cv.notify_all();
      }
    });
  }
}

DepthRenderer::~DepthRenderer() {
  if (worker_) {
    {
      std::lock_guard<std::mutex> lock(worker_->m);
      worker_->stop = true;
    }
    worker_->cv.notify_all();
    worker_->thread.join();
  }
}

void DepthRenderer::grow(const Rect& r) {
  if (r.empty()) return;
  if (touched_.empty()) {
    touched_ = r;
    return;
  }
  touched_.u0 = std::min(touched_.u0, r.u0);
  touched_.u1 = std::max(touched_.u1, r.u1);
  touched_.v0 = std::min(touched_.v0, r.v0);
  touched_.v1 = std::max(touched_.v1, r.v1);
}

void DepthRenderer::begin() {
  // Clear what the last frame touched (everything after construction).
  const Rect& p = previous_;
  if (!p.empty()) {
    for (int v = p.v0; v <= p.v1; ++v) {
      std::fill(depth_.row(v) + p.u0, depth_.row(v) + p.u1 + 1, 0.0f);
      if (options_.labels) std::fill(labels_.row(v) + p.u0, labels_.row(v) + p.u1 + 1, -1);
    }
  }
  touched_ = {0, -1, 0, -1};
  previous_ = {0, -1, 0, -1};
  primitives_.clear();
}

bool DepthRenderer::screenBounds(const Shape& shape, const Eigen::Isometry3d& X_CS, Rect& r) const {
  Eigen::Vector3d lo, hi;
  shape.localBounds(lo, hi);
  Eigen::Vector3d c[8];
  for (int i = 0; i < 8; ++i)
    c[i] = X_CS * Eigen::Vector3d((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(), (i & 4) ? hi.z() : lo.z());
  const double zn = options_.near_clip_m;
  double x0 = kInf, x1 = -kInf, y0 = kInf, y1 = -kInf;
  bool any = false;
  auto add = [&](const Eigen::Vector3d& p) {
    const double x = p.x() / p.z(), y = p.y() / p.z();
    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    any = true;
  };
  for (int i = 0; i < 8; ++i)
    if (c[i].z() >= zn) add(c[i]);
  // The box's 12 edges: corner pairs differing in one bit. Add their crossings of z = near.
  for (int i = 0; i < 8; ++i)
    for (int bit = 1; bit < 8; bit <<= 1) {
      const int j = i | bit;
      if (j == i) continue;
      const double zi = c[i].z() - zn, zj = c[j].z() - zn;
      if ((zi < 0) != (zj < 0)) {
        const double s = zi / (zi - zj);
        Eigen::Vector3d p = c[i] + s * (c[j] - c[i]);
        p.z() = zn;
        add(p);
      }
    }
  if (!any) return false;
  return camera_.pixelBounds(x0, x1, y0, y1, r.u0, r.u1, r.v0, r.v1);
}

void DepthRenderer::draw(const Shape& shape, const Eigen::Isometry3d& X_CS, int id) {
  Primitive p;
  if (!screenBounds(shape, X_CS, p.rect)) return;
  grow(p.rect);
  p.shape = shape;
  p.X_CS = X_CS;
  p.id = id;
  if (!boundingBalls(shape, X_CS, p.n_balls, p.ball_dir, p.ball_cos, p.ball_sin)) p.n_balls = 0;
  if (worker_) {
    if (primitives_.size() >= static_cast<std::size_t>(options_.max_primitives))
      throw Error("DepthRenderer", "draw", "more than RenderOptions::max_primitives (" +
                                               std::to_string(options_.max_primitives) + ") primitives in one frame");
    primitives_.push_back(p);
    return;
  }
  rasterize(p, p.rect.v0, p.rect.v1 + 1);
}

void DepthRenderer::drawPlane(const Plane& plane, int id) {
  Primitive p;
  p.plane = true;
  p.plane_C = plane;
  p.id = id;
  p.rect = {0, camera_.width() - 1, 0, camera_.height() - 1};
  grow(p.rect);
  if (worker_) {
    if (primitives_.size() >= static_cast<std::size_t>(options_.max_primitives))
      throw Error("DepthRenderer", "drawPlane", "more than RenderOptions::max_primitives primitives in one frame");
    primitives_.push_back(p);
    return;
  }
  rasterize(p, 0, camera_.height());
}

void DepthRenderer::rasterizeRows(int v_begin, int v_end) {
  for (const Primitive& p : primitives_) rasterize(p, v_begin, v_end);
}

void DepthRenderer::rasterize(const Primitive& p, int v_begin, int v_end) {
  const Rect& r = p.rect;
  const int vb = std::max(v_begin, r.v0), ve = std::min(v_end, r.v1 + 1);
  if (vb >= ve) return;
  const int w = camera_.width();
  const double* rx = camera_.raysX();
  const double* ry = camera_.raysY();
  const double zn = options_.near_clip_m;
  const int id = p.id;
  if (p.plane) {
    const Eigen::Vector3d& n = p.plane_C.normal;
    const double offset = p.plane_C.offset_m;
    for (int v = vb; v < ve; ++v) {
      float* drow = depth_.row(v);
      std::int32_t* lrow = options_.labels ? labels_.row(v) : nullptr;
      const std::size_t base = static_cast<std::size_t>(v) * w;
      for (int u = r.u0; u <= r.u1; ++u) {
        const double x = rx[base + u], y = ry[base + u];
        const double den = n.x() * x + n.y() * y + n.z();
        if (!(den != 0.0)) continue;  // also skips NaN rays
        const double t = offset / den;
        if (!(t >= zn) || !std::isfinite(t)) continue;
        const float z = static_cast<float>(t);
        if (drow[u] == 0.0f || z < drow[u]) {
          drow[u] = z;
          if (lrow) lrow[u] = id;
        }
      }
    }
    return;
  }
  const Shape& shape = p.shape;
  const Eigen::Matrix3d R_SC = p.X_CS.linear().transpose();
  const Eigen::Vector3d o_S = -R_SC * p.X_CS.translation();
  const Eigen::Vector3d a = R_SC.col(2), bx = R_SC.col(0), by = R_SC.col(1);
  if (shape.type == ShapeType::Mesh) {
    // BVH ray cast; the depth already in the pixel bounds the search (only nearer hits count).
    // Hits nearer than the near clip are skipped, so a cut mesh shows its far side.
    const TriangleMesh& mesh = *shape.mesh;
    for (int v = vb; v < ve; ++v) {
      float* drow = depth_.row(v);
      std::int32_t* lrow = options_.labels ? labels_.row(v) : nullptr;
      const std::size_t base = static_cast<std::size_t>(v) * w;
      for (int u = r.u0; u <= r.u1; ++u) {
        const double x = rx[base + u], y = ry[base + u];
        if (std::isnan(x)) continue;
        double t;
        if (!mesh.raycast(o_S, a + x * bx + y * by, zn, drow[u] > 0.0f ? drow[u] : kInf, t)) continue;
        const float z = static_cast<float>(t);
        if (drow[u] == 0.0f || z < drow[u]) {
          drow[u] = z;
          if (lrow) lrow[u] = id;
        }
      }
    }
    return;
  }
  // One pixel u of the row starting at ray index `base`: its ray against the shape (intersect()).
  auto pixel = [&](int u, std::size_t base, float* drow, std::int32_t* lrow) {
    const double x = rx[base + u], y = ry[base + u];
    if (std::isnan(x)) return;
    const Eigen::Vector3d d_S = a + x * bx + y * by;
    double t0, t1;
    if (!intersect(shape, o_S, d_S, t0, t1)) return;
    const double t = t0 >= zn ? t0 : t1;
    if (t < zn) return;
    const float z = static_cast<float>(t);
    if (drow[u] == 0.0f || z < drow[u]) {
      drow[u] = z;
      if (lrow) lrow[u] = id;
    }
  };
  // Cylinders and boxes, several pixels at a time (cast_kernel.hpp), bit-identical to pixel().
  const CastRectFn cast_rect =
      shape.type == ShapeType::Cylinder || shape.type == ShapeType::Box ? castRectFor(simdLevel()) : nullptr;
  CastConstants k{};
  if (cast_rect) {
    for (int i = 0; i < 3; ++i) k.a[i] = a[i], k.bx[i] = bx[i], k.by[i] = by[i], k.o[i] = o_S[i];
    // The per-shape constants, by the same expressions as in intersect().
    if (shape.type == ShapeType::Cylinder) {
      const double rad = shape.radius_m, hl = 0.5 * shape.length_m;
      k.cyl_c = o_S.x() * o_S.x() + o_S.y() * o_S.y() - rad * rad;
      k.num_lo[2] = -hl - o_S.z(), k.num_hi[2] = hl - o_S.z();
    } else {
      k.box = true;
      for (int i = 0; i < 3; ++i) {
        const double h = 0.5 * std::abs(shape.box_size_m[i]);
        k.num_lo[i] = -h - o_S[i], k.num_hi[i] = h - o_S[i];
      }
    }
    k.near_clip = zn;
    k.id = id;
  }
  // The kernel's image, with pixel() as its one-ray fallback.
  struct Fallback {
    decltype(pixel)& cast_pixel;
    float* depth;
    std::int32_t* labels;
    int w;
  } fallback{pixel, depth_.data.data(), options_.labels ? labels_.data.data() : nullptr, w};
  const CastImage image{rx, ry, fallback.depth, fallback.labels, w,
                        [](void* c, int u, int v) {
                          auto& f = *static_cast<Fallback*>(c);
                          const std::size_t base = static_cast<std::size_t>(v) * f.w;
                          f.cast_pixel(u, base, f.depth + base, f.labels ? f.labels + base : nullptr);
                        },
                        &fallback};
  // Pixels [ua, ub] × [va, ve).
  auto pixels = [&](int ua, int ub, int va, int vend) {
    if (cast_rect) return cast_rect(k, image, ua, ub, va, vend);
    for (int v = va; v < vend; ++v) {
      float* drow = depth_.row(v);
      std::int32_t* lrow = options_.labels ? labels_.row(v) : nullptr;
      const std::size_t base = static_cast<std::size_t>(v) * w;
      for (int u = ua; u <= ub; ++u) pixel(u, base, drow, lrow);
    }
  };
  if (p.n_balls == 0) return pixels(r.u0, r.u1, vb, ve);
  // A tile is drawn when its cone meets a ball: angle(axis, ball) <= α + β, i.e. (α < 90°,
  // β <= 90°, so α + β < 180° where the cosine decreases) cos angle >= cos(α + β).
  auto tileHits = [&](const TileCone& c) {
    if (c.empty) return false;
    if (c.cos_a <= -1) return true;
    for (int k = 0; k < p.n_balls; ++k)
      if (c.axis.dot(p.ball_dir[k]) >= c.cos_a * p.ball_cos[k] - c.sin_a * p.ball_sin[k] - 1e-12) return true;
    return false;
  };
  // Each run of adjacent drawn tiles of a tile row at once (fewer kernel calls).
  for (int ty = vb / kTile; ty * kTile < ve; ++ty) {
    const int va = std::max(vb, ty * kTile), vend = std::min(ve, ty * kTile + kTile);
    for (int tx = r.u0 / kTile; tx * kTile <= r.u1; ++tx) {
      if (!tileHits(tiles_[static_cast<std::size_t>(ty) * tiles_x_ + tx])) continue;
      int last = tx;
      while ((last + 1) * kTile <= r.u1 && tileHits(tiles_[static_cast<std::size_t>(ty) * tiles_x_ + last + 1])) ++last;
      pixels(std::max(r.u0, tx * kTile), std::min(r.u1, last * kTile + kTile - 1), va, vend);
      tx = last + 1;  // not drawn (or past the rectangle)
    }
  }
}

void DepthRenderer::finish() {
  previous_ = touched_;
  const Rect& r = touched_;
  if (r.empty()) return;
  if (worker_) {
    // Split the touched rows in two halves: the worker takes the lower one.
    const int mid = (r.v0 + r.v1 + 1) / 2;
    Worker& w = *worker_;
    unsigned long job;
    {
      std::lock_guard<std::mutex> lock(w.m);
      w.v_begin = mid;
      w.v_end = r.v1 + 1;
      job = ++w.job;
    }
    w.cv.notify_all();
    rasterizeRows(r.v0, mid);
    std::unique_lock<std::mutex> lock(w.m);
    w.cv.wait(lock, [&] { return w.done == job; });
  }
  const float lo = static_cast<float>(options_.min_range_m);
  const float hi = static_cast<float>(std::min(options_.max_range_m, 1e30));
  if (lo <= 0.0f && !std::isfinite(options_.max_range_m)) return;
  for (int v = r.v0; v <= r.v1; ++v) {
    float* drow = depth_.row(v);
    std::int32_t* lrow = options_.labels ? labels_.row(v) : nullptr;
    for (int u = r.u0; u <= r.u1; ++u)
      if (drow[u] != 0.0f && (drow[u] < lo || drow[u] > hi)) {
        drow[u] = 0.0f;
        if (lrow) lrow[u] = -1;
      }
  }
}

void DepthRenderer::render(std::span<const Shape> shapes_C, std::span<const Plane> planes_C) {
  begin();
  for (std::size_t i = 0; i < shapes_C.size(); ++i)
    draw(shapes_C[i], shapes_C[i].X_parent_shape, static_cast<int>(i));
  for (std::size_t j = 0; j < planes_C.size(); ++j)
    drawPlane(planes_C[j], static_cast<int>(shapes_C.size() + j));
  finish();
}

void DepthRenderer::render(std::span<const Shape> shapes_W, std::span<const Plane> planes_W,
                           const Eigen::Isometry3d& X_CW) {
  begin();
  for (std::size_t i = 0; i < shapes_W.size(); ++i)
    draw(shapes_W[i], X_CW * shapes_W[i].X_parent_shape, static_cast<int>(i));
  for (std::size_t j = 0; j < planes_W.size(); ++j)
    drawPlane(planes_W[j].transformed(X_CW), static_cast<int>(shapes_W.size() + j));
  finish();
}

}  // namespace setik
