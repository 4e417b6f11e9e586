#pragma once
// What the files of DepthRenderer share (depth_renderer.cpp, ray_intersect.cpp,
// tile_culling.cpp): the primitive a draw records, the tiles' cones and the culling of
// primitives by tiles. Private to src/render.
#include <Eigen/Geometry>
#include <limits>
#include <vector>

#include "setik/camera.hpp"
#include "setik/numeric.hpp"
#include "setik/render/depth_renderer.hpp"
#include "setik/shape.hpp"

namespace setik {

namespace render_detail {

// Culling of primitives by pixel tiles: every solid primitive lies inside a chain of balls
// (boundingBalls), and a tile's pixel rays lie inside a cone (TileCone); a tile whose cone
// misses every ball cannot hit the primitive and is skipped. Exact: a skipped pixel would
// have missed, so the image is the one without culling.
constexpr int kTile = 8;       // tile side [pixels]
constexpr int kMaxBalls = 12;  // balls per primitive
}  // namespace render_detail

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
  Eigen::Vector3d ball_dir[render_detail::kMaxBalls];
  double ball_cos[render_detail::kMaxBalls], ball_sin[render_detail::kMaxBalls];
};

namespace render_detail {

// The cones of the pixel rays of the camera's kTile × kTile tiles, row by row, into `tiles`
// (resized to them); returns the number of tiles per row.
int tileCones(const CameraModel& camera, std::vector<DepthRenderer::TileCone>& tiles);

// Balls covering a solid primitive: the shape lies in a cylinder of radius R about a segment
// of half-length hl (a capsule in the cylinder over its caps, a box in the cylinder about its
// longest axis); n balls of radius sqrt(R² + (s/2)²) centred on the n pieces of length s of
// the segment cover that cylinder. Returns false when the camera centre is inside a ball.
bool boundingBalls(const Shape& shape, const Eigen::Isometry3d& X_CS, int& n, Eigen::Vector3d* dir, double* cos_b,
                   double* sin_b);

// Whether tile cone `c` meets one of primitive p's balls (p.n_balls > 0), i.e. whether the
// tile may hold a pixel that hits p.
bool tileHits(const DepthRenderer::TileCone& c, const DepthRenderer::Primitive& p);

}  // namespace render_detail
}  // namespace setik
