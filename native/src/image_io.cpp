// Image files through stb_image and stb_image_write (Debian's libstb-dev, used header-only):
// they read and write PNG and JPEG with no shared library at all, where OpenCV's imgcodecs
// would bring some 170 (GDAL, HDF5, poppler …) into the add-on's package.
#include "coremorph/image_io.hpp"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <memory>

#include "coremorph/errors.hpp"

#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_WRITE_STATIC
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wsign-compare"
#endif
#include <stb/stb_image.h>
#include <stb/stb_image_write.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

namespace coremorph {
namespace {

struct StbFree {
  void operator()(void* p) const { stbi_image_free(p); }
};

std::string extension_of(const std::string& path) {
  auto dot = path.find_last_of('.');
  auto slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

// Gray (1) and gray + alpha (2) become RGB and RGBA: the add-on's images are always colour.
Image expand_channels(const std::uint8_t* src, int width, int height, int channels) {
  const int out_channels = channels == 1 ? 3 : channels == 2 ? 4 : channels;
  Image img{width, height, out_channels, {}};
  const std::size_t n = std::size_t(width) * std::size_t(height);
  img.pixels.resize(n * std::size_t(out_channels));
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* s = src + i * std::size_t(channels);
    std::uint8_t* d = img.pixels.data() + i * std::size_t(out_channels);
    if (channels <= 2) {
      d[0] = d[1] = d[2] = s[0];
      if (channels == 2) d[3] = s[1];
    } else {
      std::copy(s, s + channels, d);
    }
  }
  return img;
}

}  // namespace

Image read_image(const std::string& path) {
  int width = 0, height = 0, channels = 0;
  if (stbi_is_16_bit(path.c_str())) {
    std::unique_ptr<stbi_us, StbFree> wide(stbi_load_16(path.c_str(), &width, &height, &channels, 0));
    if (!wide) throw InputError(path + ": cannot read image (" + stbi_failure_reason() + ")");
    const std::size_t n = std::size_t(width) * std::size_t(height) * std::size_t(channels);
    std::vector<std::uint8_t> narrow(n);
    for (std::size_t i = 0; i < n; ++i) narrow[i] = std::uint8_t((wide.get()[i] + 128) / 257);
    return expand_channels(narrow.data(), width, height, channels);
  }
  std::unique_ptr<stbi_uc, StbFree> data(stbi_load(path.c_str(), &width, &height, &channels, 0));
  if (!data) throw InputError(path + ": cannot read image (" + stbi_failure_reason() + ")");
  return expand_channels(data.get(), width, height, channels);
}

void write_image(const std::string& path, const Image& image) {
  const int w = image.width, h = image.height, c = image.channels;
  if (w <= 0 || h <= 0 || (c != 3 && c != 4) ||
      image.pixels.size() != std::size_t(w) * std::size_t(h) * std::size_t(c))
    throw InputError(path + ": the image to write must be (H, W, 3|4) uint8 with H, W > 0");
  const std::string ext = extension_of(path);
  const void* px = image.pixels.data();
  int ok = 0;
  if (ext == "png") ok = stbi_write_png(path.c_str(), w, h, c, px, w * c);
  else if (ext == "jpg" || ext == "jpeg") ok = stbi_write_jpg(path.c_str(), w, h, c, px, 95);
  else if (ext == "bmp") ok = stbi_write_bmp(path.c_str(), w, h, c, px);
  else if (ext == "tga") ok = stbi_write_tga(path.c_str(), w, h, c, px);
  else throw InputError(path + ": cannot write images of type '." + ext + "' (use .png, .jpg, .bmp or .tga)");
  if (!ok) throw InputError(path + ": cannot write image");
}

}  // namespace coremorph
