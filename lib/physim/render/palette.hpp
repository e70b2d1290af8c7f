#pragma once
/// The renderer's colours (RGB in [0, 1]) and lighting constants: every
/// number that decides a pixel's value apart from the geometry. The pixel
/// tests read them from here. A fragment's colour is
/// base * (ambient + kDiffuse * max(n.l, 0)), ambient = mix(kAmbient[0],
/// kAmbient[1], (1 + n.up)/2), plus a Blinn specular kSpecular * (n.h)^48 on spheres.
namespace physim::render::palette {

inline constexpr float kZenith[3] = {0.30f, 0.50f, 0.82f};
inline constexpr float kHorizon[3] = {0.86f, 0.90f, 0.95f};
inline constexpr float kNadir[3] = {0.55f, 0.57f, 0.60f};
inline constexpr float kLightSquare[3] = {0.82f, 0.82f, 0.80f};
inline constexpr float kDarkSquare[3] = {0.50f, 0.51f, 0.52f};
inline constexpr float kSphereColor[3] = {0.90f, 0.42f, 0.18f};
inline constexpr float kLineColor[3] = {0.12f, 0.12f, 0.14f};
inline constexpr float kMeshFront[3] = {0.25f, 0.50f, 0.85f};
inline constexpr float kMeshBack[3] = {0.85f, 0.72f, 0.30f};
inline constexpr float kBodyColor[3] = {0.32f, 0.62f, 0.42f};  // rigid bodies, both sides
inline constexpr float kAmbient[2] = {0.20f, 0.40f};  // normals facing the ground, the sky
inline constexpr float kDiffuse = 0.70f;
inline constexpr float kSpecular = 0.25f;
/// Key light direction in the camera's frame: mostly from above, from the left
/// and from behind the camera, so that the visible sides are lit.
inline constexpr double kLightUp = 0.80, kLightBack = 0.45, kLightLeft = 0.35;
/// Blob shadows: darkness at the centre of a shadow cast from height 0, and
/// the penumbra's growth with height (tan of the light's angular radius).
inline constexpr double kShadowDarkness = 0.55;
inline constexpr double kPenumbraSlope = 0.15;
/// A sphere so high that its blob would exceed this many radii casts none: its
/// darkness would be below kShadowDarkness / 9 = 6 %, and such wide blobs are
/// what makes shadows costly (overdraw).
inline constexpr double kMaxBlobGrowth = 3.0;
/// Shadows need the light this far above the plane (cos of its angle to the normal).
inline constexpr double kShadowMinCosine = 0.05;
/// Infinite planes fade into the horizon colour from this fraction of their extent.
inline constexpr double kFogStart = 0.3;

}  // namespace physim::render::palette
