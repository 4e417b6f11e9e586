// DepthRenderer (depth_renderer.hpp): construction, the frame (begin, draw, drawPlane, finish),
// the rasterization of a primitive over its rectangle, and the helper thread of threads = 2.
// Elsewhere: the ray–shape intersection (ray_intersect.cpp), the culling by tiles
// (tile_culling.cpp), the rectangle casts (cast_kernel.hpp; SSE2 here, cast_kernel_avx*.cpp).
#include "setik/render/depth_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "setik/simd_sse2.hpp"
#include "cast_kernel.hpp"
#include "depth_renderer_internal.hpp"
#include "setik/error.hpp"
#include "setik/simd.hpp"

namespace setik {

namespace {
using render_detail::CastConstants;
using render_detail::CastImage;
using CastRectFn = void (*)(const CastConstants&, const CastImage&, int, int, int, int);


using render_detail::kTile;

// The rectangle cast of `level` (nullptr: none, cast one ray at a time).
CastRectFn castRectFor([[maybe_unused]] SimdLevel level) {
#if defined(SETIK_X86_DISPATCH)
  if (level == SimdLevel::Avx512) return render_detail::castRectAvx512;
  if (level == SimdLevel::Avx) return render_detail::castRectAvx;
#endif
#if defined(__SSE2__)
  return render_detail::castRect<simd::Sse2<double>>;
#else
  return nullptr;
#endif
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
  // The cone of each tile's pixel rays (tile_culling.cpp).
  tiles_x_ = render_detail::tileCones(camera_, tiles_);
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
  if (!render_detail::boundingBalls(shape, X_CS, p.n_balls, p.ball_dir, p.ball_cos, p.ball_sin)) p.n_balls = 0;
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
  // Depth t (and the label) into pixel u of a row where it is nearer than what is there.
  auto keepNearer = [id](float* drow, std::int32_t* lrow, int u, double t) {
    const float z = static_cast<float>(t);
    if (drow[u] == 0.0f || z < drow[u]) {
      drow[u] = z;
      if (lrow) lrow[u] = id;
    }
  };
  // pixel(u, base, drow, lrow) for the pixels [ua, ub] × [va, vend): base is the row's first ray
  // index, drow and lrow its depths and labels (nullptr: none).
  auto eachPixel = [&](int ua, int ub, int va, int vend, auto&& pixel) {
    for (int v = va; v < vend; ++v) {
      float* drow = depth_.row(v);
      std::int32_t* lrow = options_.labels ? labels_.row(v) : nullptr;
      const std::size_t base = static_cast<std::size_t>(v) * w;
      for (int u = ua; u <= ub; ++u) pixel(u, base, drow, lrow);
    }
  };
  if (p.plane) {
    const Eigen::Vector3d& n = p.plane_C.normal;
    const double offset = p.plane_C.offset_m;
    eachPixel(r.u0, r.u1, vb, ve, [&](int u, std::size_t base, float* drow, std::int32_t* lrow) {
      const double x = rx[base + u], y = ry[base + u];
      const double den = n.x() * x + n.y() * y + n.z();
      if (!(den != 0.0)) return;  // also skips NaN rays
      const double t = offset / den;
      if (!(t >= zn) || !std::isfinite(t)) return;
      keepNearer(drow, lrow, u, t);
    });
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
    eachPixel(r.u0, r.u1, vb, ve, [&](int u, std::size_t base, float* drow, std::int32_t* lrow) {
      const double x = rx[base + u], y = ry[base + u];
      if (std::isnan(x)) return;
      double t;
      if (!mesh.raycast(o_S, a + x * bx + y * by, zn, drow[u] > 0.0f ? drow[u] : kInf, t)) return;
      keepNearer(drow, lrow, u, t);
    });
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
    keepNearer(drow, lrow, u, t);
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
    eachPixel(ua, ub, va, vend, pixel);
  };
  if (p.n_balls == 0) return pixels(r.u0, r.u1, vb, ve);
  // A tile is drawn when its cone meets one of the primitive's balls (tile_culling.cpp).
  auto tileHits = [&](const TileCone& c) { return render_detail::tileHits(c, p); };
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
