#pragma once
/// Frames of a simulation: the scene's static geometry (radii, springs,
/// triangles, planes), the camera and stage fixed from the first sample, and
/// one PNG per frame, `DIR/frame_000123.png`, with provenance.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "physim/model/model.hpp"
#include "physim/render/camera.hpp"
#include "physim/render/draw_list.hpp"
#include "physim/render/gl_context.hpp"
#include "physim/render/renderer.hpp"

namespace physim::render {

/// What a frame draws besides positions, fixed for the run.
struct SceneGeometry {
  std::vector<double> radius;                 ///< [m] per particle; 0: a point
  std::vector<std::array<int, 2>> springs;    ///< particle index pairs, drawn as lines
  std::vector<std::array<int, 3>> triangles;  ///< particle index triples, one two-sided mesh
  /// With markers_listed, the particles drawn as spheres (scene_geometry(): all but
  /// the radius-less mesh vertices); otherwise every particle is.
  std::vector<int> markers;
  bool markers_listed = false;
  std::vector<RenderPlane> planes;
};

/// The geometry of a Model: radii, springs, cloth triangles and collision planes.
SceneGeometry scene_geometry(const Model& model);

/// `output.frames` resolved.
struct FrameSettings {
  std::string dir = "frames";        ///< where the PNG files go (created if missing)
  double fps = 30.0;                 ///< frames per simulated second, > 0
  RenderSettings image;              ///< size and supersampling
  std::optional<CameraDesc> camera;  ///< none: auto_camera() with fov_deg and up
  double fov_deg = 40.0;             ///< automatic camera: vertical field of view [deg]
  Vec3 up = Vec3::UnitZ();           ///< automatic camera: image up
};

/// Radius-less particles are drawn as spheres of this fraction of the scene's
/// bounding radius (Bounds::radius of the first sample).
constexpr double kPointRadiusFraction = 0.01;

/// "frame_000123.png" (at least six digits).
std::string frame_file_name(std::int64_t frame);

class FrameWriter {
 public:
  /// `x0`: the positions of the first sample (3 x N), which fix the automatic
  /// camera, the checker size and the size of radius-less particles.
  /// `scene_sha256` goes into every PNG's provenance.
  /// @throws RenderError (no GL context), IoError (the directory cannot be created).
  FrameWriter(GlContext& context, SceneGeometry geometry, const FrameSettings& settings,
              const Matrix3Xd& x0, std::string scene_sha256);

  /// The image of positions `x` (3 x N).
  Image render(const Matrix3Xd& x);
  /// Renders `x` and writes it as frame `frame` at time `t` [s]. @throws IoError.
  void write(std::int64_t frame, double t, const Matrix3Xd& x);

  std::string frame_path(std::int64_t frame) const;
  const Camera& camera() const { return camera_; }
  const Stage& stage() const { return stage_; }
  std::int64_t frames_written() const { return frames_written_; }

 private:
  void fill_draw_list(const Matrix3Xd& x);

  SceneGeometry geometry_;
  FrameSettings settings_;
  std::string scene_sha256_;
  Renderer renderer_;
  Camera camera_;
  Stage stage_;
  double point_radius_ = 0.0;
  DrawList list_;
  std::int64_t frames_written_ = 0;
};

}  // namespace physim::render
