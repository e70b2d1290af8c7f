#pragma once
/// Finds and loads the render module (module_api.hpp) the first time frames are
/// asked for, and checks that it comes from this build.
#include <memory>
#include <string>
#include <vector>

#include "physim/render/gl_context.hpp"
#include "physim/render/module_api.hpp"

namespace physim::render {

/// The module's file name.
inline constexpr const char* kModuleFileName = "physim_render.so";
/// An environment variable naming the module's path, tried instead of the
/// default places when set (tests, unusual installs).
inline constexpr const char* kModuleEnvironment = "PHYSIM_RENDER_MODULE";

/// Where the module is looked for, in order: $PHYSIM_RENDER_MODULE alone when
/// set and not empty (relative to the working directory); otherwise the directory of the running executable
/// (/proc/self/exe: the build tree puts the module beside `physim`), then
/// ../lib/physim/ from it (the installed layout).
std::vector<std::string> module_search_path();

/// The loaded module's table. The module stays loaded until the process ends
/// (OSMesa and LLVM are never unloaded). Thread-unsafe on first use.
/// @throws RenderError naming every path tried and why each failed (dlerror(),
/// a missing entry point, or an ABI, layout or version mismatch).
const ModuleTable& render_module();

/// A FrameSink from the render module, deleted through the module.
struct SinkDeleter {
  void (*destroy)(FrameSink*) noexcept = nullptr;
  void operator()(FrameSink* sink) const noexcept { destroy(sink); }
};
using FrameSinkPtr = std::unique_ptr<FrameSink, SinkDeleter>;

/// Loads the module when needed and makes a FrameSink.
/// @throws RenderError (no module, no GL context), IoError (the frames directory).
FrameSinkPtr make_frame_sink(const FrameRequest& request);

/// Raises a ModuleError as IoError or RenderError.
[[noreturn]] void raise(const ModuleError& error);

}  // namespace physim::render
