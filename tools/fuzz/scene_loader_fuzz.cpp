// libFuzzer target on the scene loader: any bytes, as a scene file, must end in
// a loaded scene or one of the loader's documented errors (SceneError, with
// at least one diagnostic, each with a message; UsageError; ResourceError), never a crash, a hang,
// a sanitizer report or another exception. A loaded scene must also build its
// model. Built by tools/sanitize.sh with clang, AddressSanitizer and
// UndefinedBehaviorSanitizer; seeded with scenes/ and tests/data/bad_scenes/.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "physim/core/errors.hpp"
#include "physim/scene/build_model.hpp"
#include "physim/scene/scene_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    // The resource hooks' counting (scene_size.hpp) runs on the same bytes; they refuse nothing here.
    physim::scene::LoadChecks checks;
    checks.before_parse = [](const physim::scene::ParseSize&) {};
    checks.before_generators = [](const physim::scene::SceneDesc&, const physim::scene::ParseSize&,
                                  const physim::scene::SceneCounts&) {};
    const physim::scene::SceneDesc scene = physim::scene::load_scene_text(text, "fuzz.yaml", {}, &checks);
    const physim::Model model = physim::scene::build_model(scene);
    (void)model;
  } catch (const physim::SceneError& e) {
    // Every diagnostic says something (line 0 is allowed: the "N more errors" note has no place).
    if (e.diagnostics().empty()) std::abort();
    for (const physim::Diagnostic& d : e.diagnostics()) {
      if (d.message.empty() || d.line < 0 || d.column < 0) std::abort();
    }
  } catch (const physim::UsageError&) {
  } catch (const physim::ResourceError&) {
  }
  return 0;
}
