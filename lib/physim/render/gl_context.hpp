#pragma once
/// The off-screen OpenGL context the renderer draws into, behind a small
/// interface so that another back end (EGL, a GPU) can replace OSMesa.
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace physim::render {

/// The renderer could not get or use a GL context (no OSMesa, a shader that
/// does not compile): an environment problem, not a user error.
class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An OpenGL 2.1-or-later compatibility context with an RGBA8 colour buffer and
/// a depth buffer of at least 24 bits, rendering off screen.
class GlContext {
 public:
  virtual ~GlContext() = default;
  /// Makes the context current on a framebuffer of width x height pixels
  /// (reallocated when the size changes). @throws RenderError.
  virtual void bind(int width, int height) = 0;
  /// Waits for the GL to finish (glFinish) and copies the framebuffer into
  /// `rgba` as 8-bit RGBA, top row first (GL's bottom-up rows flipped).
  virtual void read_rgba(std::vector<std::uint8_t>& rgba) = 0;
  /// "OSMesa: llvmpipe (LLVM 15.0.6, 256 bits), OpenGL 4.5 (Compatibility Profile) Mesa 22.3.6".
  virtual std::string describe() const = 0;
};

/// An OSMesa (Mesa's software rasteriser, llvmpipe) context: no display, no GPU.
/// llvmpipe uses LP_NUM_THREADS rasteriser threads when that variable is set
/// (one per core otherwise); the pixels do not depend on it.
/// @throws RenderError when OSMesa cannot create a context.
std::unique_ptr<GlContext> make_osmesa_context();

}  // namespace physim::render
