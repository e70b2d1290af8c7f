// output.frames: defaults, the automatic camera, overrides, and the checks
// only the loader can make (the corpus in tests/data/bad_scenes has the rest).
#include <catch2/catch.hpp>

#include "physim/core/errors.hpp"
#include "physim/scene/scene_loader.hpp"

using namespace physim;
using namespace physim::scene;

namespace {

std::string first_error(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  try {
    load_scene_text(yaml, "f.yaml", overrides);
  } catch (const SceneError& e) {
    return e.diagnostics().front().format();
  }
  return "";
}

}  // namespace

TEST_CASE("a scene without output.frames has no frames, and an empty mapping has the defaults", "[scene]") {
  CHECK_FALSE(load_scene_text("duration: 1.0\n", "f.yaml").output.frames.has_value());
  const SceneDesc s = load_scene_text("duration: 1.0\noutput: {frames: {}}\n", "f.yaml");
  REQUIRE(s.output.frames.has_value());
  const FramesDesc& f = *s.output.frames;
  CHECK(f.dir.empty());  // <output stem>_frames beside the output (app/frames_location.hpp)
  CHECK(f.fps == 30.0);
  CHECK(f.width == 640);
  CHECK(f.height == 480);
  CHECK(f.samples == 2);
  CHECK_FALSE(f.camera.placed);
  CHECK(f.camera.fov == 40.0);
  CHECK(f.camera.up == Vec3::UnitZ());
}

TEST_CASE("frames keys are read, and fov and up alone tune the automatic camera", "[scene]") {
  const SceneDesc s = load_scene_text(
      "duration: 1.0\noutput:\n  frames: {dir: shots, fps: 24, size: [320, 200], samples: 3,\n"
      "           camera: {fov: 30, up: [0, 1, 0]}}\n",
      "f.yaml");
  const FramesDesc& f = *s.output.frames;
  CHECK(f.dir == "shots");
  CHECK(f.fps == 24.0);
  CHECK(f.width == 320);
  CHECK(f.height == 200);
  CHECK(f.samples == 3);
  CHECK_FALSE(f.camera.placed);
  CHECK(f.camera.fov == 30.0);
  CHECK(f.camera.up == Vec3::UnitY());

  const SceneDesc placed = load_scene_text(
      "duration: 1.0\noutput: {frames: {camera: {eye: [4, -6, 3], target: [0, 0, 0.5]}}}\n", "f.yaml");
  CHECK(placed.output.frames->camera.placed);
  CHECK(placed.output.frames->camera.eye == Vec3(4, -6, 3));
  CHECK(placed.output.frames->camera.target == Vec3(0, 0, 0.5));
}

TEST_CASE("frames settings can be set and checked through --set", "[scene]") {
  const SceneDesc s = load_scene_text("duration: 1.0\n", "f.yaml", {"output.frames.fps=12", "output.frames.size=[64, 48]"});
  REQUIRE(s.output.frames.has_value());
  CHECK(s.output.frames->fps == 12.0);
  CHECK(s.output.frames->width == 64);
  CHECK(first_error("duration: 1.0\n", {"output.frames.camera.eye=[1, 2, 3]"}) ==
        "--set output.frames.camera.eye=[1, 2, 3]: error: output.frames.camera.eye: given without target\n"
        "  hint: give both eye and target, or neither for the automatic camera that frames the scene");
}

TEST_CASE("a camera looking along a custom up is refused at up", "[scene]") {
  CHECK(first_error("duration: 1.0\noutput:\n  frames:\n    camera: {eye: [0, 0, 0], target: [0, 2, 0], up: [0, -1, 0]}\n") ==
        "f.yaml:4:53: error: output.frames.camera.up: up [0, -1, 0] is parallel to the line of sight "
        "target - eye = [0, 2, 0]\n"
        "  hint: give an `up` across the line of sight, e.g. `up: [0, 1, 0]` for a camera looking down");
  // Nearly parallel but beyond kMinUpSine (1e-3) is fine: the image is merely rolled.
  CHECK(first_error("duration: 1.0\noutput:\n  frames:\n    camera: {eye: [0, 0, 0], target: [0, 2, 0], up: [0.01, 1, 0]}\n") == "");
}
