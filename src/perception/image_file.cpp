#include "image_file.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "setik/error.hpp"

namespace setik::detail {

std::vector<unsigned char> readImageFile(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw Error(path, "", "is a directory (" + what + " expected)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path, "", "cannot open " + what);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

ImageFormat imageFormatOf(const std::vector<unsigned char>& b) {
  const auto starts = [&b](std::initializer_list<unsigned char> sig) {
    return b.size() >= sig.size() && std::equal(sig.begin(), sig.end(), b.begin());
  };
  if (starts({0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'})) return ImageFormat::Png;
  if (starts({0xff, 0xd8, 0xff})) return ImageFormat::Jpeg;
  if (starts({'I', 'I', 0x2a, 0x00}) || starts({'M', 'M', 0x00, 0x2a})) return ImageFormat::Tiff;
  if (starts({'B', 'M'})) return ImageFormat::Bmp;
  // Netpbm: 'P' then 1..6 (bitmap, graymap, pixmap; ASCII or binary), then white space.
  if (b.size() >= 3 && b[0] == 'P' && b[1] >= '1' && b[1] <= '6' &&
      (b[2] == ' ' || b[2] == '\n' || b[2] == '\r' || b[2] == '\t'))
    return ImageFormat::Pnm;
  return ImageFormat::Other;
}

}  // namespace setik::detail
