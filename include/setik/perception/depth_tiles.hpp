#pragma once
// DepthTiles — scratch memory for DepthDistanceEvaluator's evaluation of many control points in
// one depth image: the image summarized in tiles of kWidth × kHeight pixels (per tile, its
// number of valid pixels and their smallest and largest depth). A tile is summarized the first
// time a control point's window needs it, and the other points of the same call reuse the
// summary: they count whole tiles at once and skip the tiles that cannot hold a candidate
// nearer than their best so far. Sized once for an image size; every evaluate() call that is
// given it starts afresh, so no summary outlives its frame. One thread at a time.
#include <cstdint>
#include <vector>

namespace setik {

class DepthTiles {
 public:
  static constexpr int kWidth = 16, kHeight = 8;  // tile size [px]

  DepthTiles(int image_width, int image_height);  // throws setik::Error for a size <= 0

  int imageWidth() const { return width_; }
  int imageHeight() const { return height_; }

  // One tile's summary; valid only while stamp equals the current frame.
  struct Summary {
    float d_min = 0, d_max = 0;  // of its valid pixels [m] (+inf / −inf when there is none)
    int valid = 0;               // its valid pixels
    std::uint32_t stamp = 0;
  };
  // Forgets every summary (O(1)).
  void beginFrame();
  // The tile's entry and whether it already holds this frame's summary.
  Summary& at(int tx, int ty) { return tiles_[static_cast<std::size_t>(ty) * tiles_x_ + tx]; }
  bool current(const Summary& s) const { return s.stamp == frame_; }
  void markCurrent(Summary& s) const { s.stamp = frame_; }

 private:
  int width_, height_, tiles_x_;
  std::uint32_t frame_ = 0;
  std::vector<Summary> tiles_;
};

}  // namespace setik
