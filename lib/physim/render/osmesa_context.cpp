// The OSMesa back end of GlContext: Mesa renders into a buffer we own.
#include <GL/osmesa.h>

#include <cstring>

#include "physim/render/gl_context.hpp"

namespace physim::render {

namespace {

class OsmesaContext final : public GlContext {
 public:
  OsmesaContext() {
    // RGBA8, 24-bit depth, no stencil or accumulation; the compatibility
    // profile keeps client-side vertex arrays (no buffer objects to manage).
    const int attributes[] = {OSMESA_FORMAT,       OSMESA_RGBA, OSMESA_DEPTH_BITS, 24,
                              OSMESA_STENCIL_BITS, 0,           OSMESA_ACCUM_BITS, 0,
                              OSMESA_PROFILE,      OSMESA_COMPAT_PROFILE, 0};
    context_ = OSMesaCreateContextAttribs(attributes, nullptr);
    if (context_ == nullptr) {
      throw RenderError("cannot create an OSMesa context (is libOSMesa from Mesa installed?)");
    }
  }
  ~OsmesaContext() override { OSMesaDestroyContext(context_); }
  OsmesaContext(const OsmesaContext&) = delete;
  OsmesaContext& operator=(const OsmesaContext&) = delete;

  void bind(int width, int height) override {
    if (width != width_ || height != height_) {
      buffer_.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4, 0);
      width_ = width;
      height_ = height;
    }
    if (!OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, width, height)) {
      throw RenderError("OSMesa cannot render a " + std::to_string(width) + " x " +
                        std::to_string(height) + " framebuffer");
    }
  }

  void read_rgba(std::vector<std::uint8_t>& rgba) override {
    glFinish();
    // OSMesa's rows run bottom-up (OSMESA_Y_UP); images run top-down.
    const std::size_t row = static_cast<std::size_t>(width_) * 4;
    rgba.resize(buffer_.size());
    for (int y = 0; y < height_; ++y) {
      std::memcpy(rgba.data() + static_cast<std::size_t>(y) * row,
                  buffer_.data() + static_cast<std::size_t>(height_ - 1 - y) * row, row);
    }
  }

  std::string describe() const override {
    const auto text = [](GLenum name) {
      const GLubyte* s = glGetString(name);
      return s != nullptr ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
    };
    return "OSMesa: " + text(GL_RENDERER) + ", OpenGL " + text(GL_VERSION);
  }

 private:
  OSMesaContext context_ = nullptr;
  std::vector<std::uint8_t> buffer_;
  int width_ = 0;
  int height_ = 0;
};

}  // namespace

std::unique_ptr<GlContext> make_osmesa_context() { return std::make_unique<OsmesaContext>(); }

}  // namespace physim::render
