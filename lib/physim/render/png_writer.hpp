#pragma once
/// PNG files with provenance, byte-identical for the same image and text
/// (fixed zlib level and filters, no time chunk), written atomically.
#include <string>
#include <utility>
#include <vector>

#include "physim/render/renderer.hpp"

namespace physim::render {

/// tEXt chunks, in order: keyword (1-79 Latin-1 characters) and text.
using PngText = std::vector<std::pair<std::string, std::string>>;

/// The PNG encoding of `image` (8-bit RGB, zlib level 6, adaptive filters)
/// with `text` as uncompressed tEXt chunks before the image data.
/// @throws IoError when libpng fails.
std::vector<unsigned char> encode_png(const Image& image, const PngText& text);

/// Writes encode_png() to `path` through a temporary file in the same
/// directory ("NAME.png.partial"), renamed over `path` once complete: a reader
/// never sees a truncated PNG, and writing the same frame again is harmless.
/// @throws IoError naming the path.
void write_png_atomically(const std::string& path, const Image& image, const PngText& text);

}  // namespace physim::render
