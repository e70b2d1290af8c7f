// A stand-in render module with the right entry point and a wrong ABI version:
// physim must refuse it with a message naming both versions (test_render_module.py).
#include "physim/render/module_api.hpp"

namespace {
constexpr physim::render::ModuleTable kTable = {physim::render::kModuleAbiVersion + 1000, 0, "0", "none", nullptr,
                                                nullptr};
}

extern "C" __attribute__((visibility("default"))) const physim::render::ModuleTable* physim_render_module_v1() {
  return &kTable;
}
