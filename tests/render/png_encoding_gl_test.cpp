// PNG encodings: every choice of level, strategy and filter is lossless and
// deterministic; the frames' choice compresses.
#include <catch2/catch.hpp>

#include <png.h>

#include <cmath>

#include "physim/render/png_writer.hpp"

using namespace physim;
using namespace physim::render;

namespace {

/// A rendered-looking image: a vertical gradient, a checker and a disc of noise.
Image test_image(int w, int h) {
  Image image;
  image.width = w;
  image.height = h;
  image.rgb.resize(static_cast<std::size_t>(w * h * 3));
  unsigned state = 12345u;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = image.rgb.data() + 3 * (static_cast<std::size_t>(y) * w + x);
      const bool dark = ((x / 8) + (y / 8)) % 2 == 0;
      p[0] = static_cast<std::uint8_t>(dark ? 128 : 200);
      p[1] = static_cast<std::uint8_t>(100 + y);
      p[2] = static_cast<std::uint8_t>(255 - y);
      if (std::hypot(x - w / 2.0, y - h / 2.0) < h / 4.0) {
        state = state * 1664525u + 1013904223u;  // a fixed LCG: the same noise every run
        p[0] = static_cast<std::uint8_t>(state >> 24);
      }
    }
  }
  return image;
}

/// Decodes with libpng's simplified API into 8-bit RGB.
std::vector<std::uint8_t> decode(const std::vector<unsigned char>& png, int& w, int& h) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  REQUIRE(png_image_begin_read_from_memory(&image, png.data(), png.size()) != 0);
  image.format = PNG_FORMAT_RGB;
  std::vector<std::uint8_t> rgb(PNG_IMAGE_SIZE(image));
  REQUIRE(png_image_finish_read(&image, nullptr, rgb.data(), 0, nullptr) != 0);
  w = static_cast<int>(image.width);
  h = static_cast<int>(image.height);
  return rgb;
}

}  // namespace

TEST_CASE("every PNG encoding is lossless and gives the same bytes twice", "[render]") {
  const Image image = test_image(96, 64);
  using F = PngEncoding::Filter;
  for (const int level : {0, 1, 6, 9}) {
    for (const bool rle : {false, true}) {
      for (const F filter : {F::kNone, F::kSub, F::kUp, F::kAverage, F::kPaeth, F::kAdaptive}) {
        const PngEncoding encoding{level, rle, filter};
        const std::vector<unsigned char> png = encode_png(image, {{"physim:frame", "7"}}, encoding);
        CHECK(encode_png(image, {{"physim:frame", "7"}}, encoding) == png);
        int w = 0, h = 0;
        const std::vector<std::uint8_t> rgb = decode(png, w, h);
        CHECK(w == image.width);
        CHECK(h == image.height);
        CHECK(rgb == image.rgb);
      }
    }
  }
}

TEST_CASE("the frames' PNG encoding compresses and differs from the old default", "[render]") {
  const Image image = test_image(96, 64);
  const std::vector<unsigned char> stored = encode_png(image, {}, PngEncoding{0, false, PngEncoding::Filter::kNone});
  const std::vector<unsigned char> frames = encode_png(image, {});
  // 18 kB of raw pixels; the gradient and checker compress well, the noise disc not.
  CHECK(frames.size() < stored.size() / 2);
  CHECK(frames == encode_png(image, {}, PngEncoding{1, false, PngEncoding::Filter::kSub}));
  CHECK(frames != encode_png(image, {}, PngEncoding{6, false, PngEncoding::Filter::kAdaptive}));
}
