#include "setik/perception/depth_tiles.hpp"

#include <string>

#include "setik/error.hpp"

namespace setik {

DepthTiles::DepthTiles(int image_width, int image_height)
    : width_(image_width), height_(image_height), tiles_x_((image_width + kWidth - 1) / kWidth) {
  if (image_width <= 0 || image_height <= 0)
    throw Error("DepthTiles", "image size",
                std::to_string(image_width) + "x" + std::to_string(image_height) + " is not positive");
  tiles_.resize(static_cast<std::size_t>(tiles_x_) * ((image_height + kHeight - 1) / kHeight));
}

void DepthTiles::beginFrame() {
  if (++frame_ == 0) {  // wrapped: clear the stamps so that none matches by chance
    for (Summary& s : tiles_) s.stamp = 0;
    frame_ = 1;
  }
}

}  // namespace setik
