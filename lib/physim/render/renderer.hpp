#pragma once
/// Draws a DrawList through a GlContext into an 8-bit RGB image: sky
/// gradient, checker planes with soft blob shadows, shaded sphere impostors,
/// lines and two-sided triangle meshes, one key light and a hemisphere
/// ambient term, supersampled and box-filtered down for anti-aliasing.
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "physim/render/camera.hpp"
#include "physim/render/draw_list.hpp"
#include "physim/render/frame_setup.hpp"
#include "physim/render/gl_context.hpp"

namespace physim::render {

/// An 8-bit RGB image, rows top-down, 3 bytes per pixel.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;
  /// Pixel (x, y) from the top-left corner: {r, g, b}.
  std::array<std::uint8_t, 3> at(int x, int y) const {
    const std::size_t i = 3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                               static_cast<std::size_t>(x));
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
};

/// Sizes that do not change from frame to frame, derived from the scene's
/// extent (see FrameWriter), in metres.
struct Stage {
  double checker_size = 1.0;     ///< side of one checker square [m]
  double plane_extent = 100.0;   ///< half side of the square drawn for an infinite plane [m]
  Vec3 focus = Vec3::Zero();     ///< where infinite planes are centred (projected onto them)
  Vec3 up = Vec3::UnitZ();       ///< unit, towards the sky (sky gradient, ambient, key light)
};

/// The key light's direction (unit, towards the light) for a camera and the
/// sky direction `up`: palette::kLightUp up + kLightBack back - kLightLeft right,
/// normalised, where back is the horizontal direction towards the camera.
Vec3 key_light(const Camera& camera, const Vec3& up);

class Renderer {
 public:
  /// Binds `context` at the supersampled size and compiles the shaders.
  /// @throws RenderError when the context or a shader fails.
  Renderer(GlContext& context, const RenderSettings& settings);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Draws one frame and reads it back. Same inputs, same bytes.
  Image render(const DrawList& list, const Camera& camera, const Stage& stage);

  const RenderSettings& settings() const { return settings_; }

 private:
  struct Programs;
  GlContext& context_;
  RenderSettings settings_;
  std::unique_ptr<Programs> programs_;
  std::vector<std::uint8_t> rgba_;  // supersampled read-back
  std::vector<float> scratch_;      // vertex arrays, reused
  std::vector<float> scratch2_;
  std::vector<float> scratch3_;
  std::vector<unsigned> indices_;
};

}  // namespace physim::render
