#include "physim/render/module_loader.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <new>
#include <filesystem>

#include "physim/core/errors.hpp"
#include "physim/core/version.hpp"

namespace physim::render {

namespace {

std::string hex(std::uint64_t value) {
  static const char digits[] = "0123456789abcdef";
  std::string text(16, '0');
  for (int i = 15; i >= 0; --i, value >>= 4) text[static_cast<std::size_t>(i)] = digits[value & 15u];
  return text;
}

/// Loads `path` and checks its table; empty `why` on success.
const ModuleTable* try_load(const std::string& path, std::string& why) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    why = "no such file";
    return nullptr;
  }
  // RTLD_LOCAL: the module's symbols (and OSMesa's) stay out of the global
  // scope; RTLD_NOW: an unresolved symbol fails here, not in the middle of a run.
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* message = dlerror();
    why = message != nullptr ? message : "dlopen failed";
    return nullptr;
  }
  dlerror();
  void* symbol = dlsym(handle, kModuleEntryName);
  if (symbol == nullptr) {
    const char* message = dlerror();
    why = std::string("not a physim render module: no symbol ") + kModuleEntryName +
          (message != nullptr ? std::string(" (") + message + ")" : std::string());
    dlclose(handle);
    return nullptr;
  }
  const auto entry = reinterpret_cast<ModuleEntry>(symbol);
  const ModuleTable* table = entry();
  if (table == nullptr || table->abi_version != kModuleAbiVersion) {
    why = "render module ABI version " + (table == nullptr ? std::string("?") : std::to_string(table->abi_version)) +
          ", this physim needs " + std::to_string(kModuleAbiVersion);
  } else if (table->layout != module_layout_fingerprint() ||
             std::string(table->physim_version) != kVersion || std::string(table->compiler) != kCompiler) {
    why = std::string("built from another physim (version ") + table->physim_version + ", " + table->compiler +
          ", layout " + hex(table->layout) + "; this physim: " + kVersion + ", " + kCompiler + ", layout " +
          hex(module_layout_fingerprint()) + ")";
  } else {
    return table;  // kept loaded for the life of the process
  }
  dlclose(handle);
  return nullptr;
}

}  // namespace

std::vector<std::string> module_search_path() {
  const char* override_path = std::getenv(kModuleEnvironment);
  if (override_path != nullptr && override_path[0] != '\0') {
    // Made absolute: dlopen would look a bare file name up in the library path.
    std::error_code ec;
    const std::filesystem::path absolute = std::filesystem::absolute(override_path, ec);
    return {ec ? std::string(override_path) : absolute.string()};
  }
  std::vector<std::string> paths;
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const std::filesystem::path dir = exe.parent_path();
    paths.push_back((dir / kModuleFileName).string());
    paths.push_back((dir.parent_path() / "lib" / "physim" / kModuleFileName).string());
  }
  return paths;
}

const ModuleTable& render_module() {
  static const ModuleTable* loaded = nullptr;
  if (loaded != nullptr) return *loaded;
  std::string tried;
  const std::vector<std::string> paths = module_search_path();
  for (const std::string& path : paths) {
    std::string why;
    loaded = try_load(path, why);
    if (loaded != nullptr) return *loaded;
    tried += "\n  " + path + ": " + why;
  }
  if (paths.empty()) tried = "\n  (the executable's directory is unknown: /proc/self/exe cannot be read)";
  throw RenderError(std::string("the render module cannot be loaded; tried:") + tried +
                    "\n  hint: frames need " + kModuleFileName + " from the same build as physim, beside the " +
                    "physim binary or in ../lib/physim/; set " + kModuleEnvironment + " to its path");
}

void raise(const ModuleError& error) {
  if (error.kind == ModuleError::Kind::kIo) throw IoError(error.message);
  if (error.kind == ModuleError::Kind::kMemory) throw std::bad_alloc();  // exit 6, as anywhere else
  throw RenderError(error.message);
}

FrameSinkPtr make_frame_sink(const FrameRequest& request) {
  const ModuleTable& module = render_module();
  ModuleError error;
  FrameSink* sink = module.create(request, error);
  if (sink == nullptr) raise(error);
  return FrameSinkPtr(sink, SinkDeleter{module.destroy});
}

}  // namespace physim::render
