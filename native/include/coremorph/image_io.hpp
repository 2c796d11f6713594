#pragma once
// Reading and writing image files (PNG, JPEG, BMP, TGA) as 8-bit RGB(A).
#include <string>

#include "coremorph/image_warp.hpp"

namespace coremorph {

/// The image file at `path` as 3 (RGB) or 4 (RGBA) channels of uint8: gray becomes RGB,
/// gray + alpha RGBA, 16-bit samples are scaled to 8 bits. Reads PNG, JPEG, BMP, TGA, GIF
/// (first frame), PSD, HDR and PNM. Throws InputError naming the file and the reason.
Image read_image(const std::string& path);

/// Writes a 3- or 4-channel image; the format follows the extension: .png, .jpg/.jpeg
/// (quality 95), .bmp or .tga. Throws InputError for another extension, a bad image or a
/// file that cannot be written.
void write_image(const std::string& path, const Image& image);

}  // namespace coremorph
