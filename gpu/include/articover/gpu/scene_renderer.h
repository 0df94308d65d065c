#pragma once
// The robot camera's view of a world: what `articover render` writes and what the golden-image
// tests check. ROI texels red (unobserved) / green (observed, from a CoverageState), ROI atlas
// gaps dark red, other geometry in its material colour with headlight Lambert shading, the
// floor lighter, the background dark. ROIs are one-sided (back faces are not drawn) and win the
// depth test over the surface they lie on (polygon offset). Camera model: camera.h.
// Needs the GlContext it was created with to be current on the calling thread.
#include <memory>
#include <string>

#include "articover/core/image.h"
#include "articover/core/world.h"
#include "articover/gpu/context.h"

namespace articover::gpu {

class SceneRenderer {
 public:
  /// Uploads `world` (which must outlive the renderer) into `context` (made current).
  SceneRenderer(GlContext& context, const World& world);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  /// Renders a width x height RGBA8 picture (row 0 = top) from the camera at X_WC with the
  /// links posed by `state` (articulations) and the ROI colours from `coverage`.
  Image Render(const WorldState& state, const CoverageState& coverage, const Iso3& X_WC,
               const CameraIntrinsics& intrinsics);
  /// The same from the state's own camera (CameraPose(state), world.robot.camera).
  Image Render(const WorldState& state, const CoverageState& coverage);

  /// ROIs only (`articover render --roi-only`): the ROIs drawn as always, without occlusion by
  /// the scene, and the scene over them faint (a fifth of its colour, blended), so that ROIs
  /// inside closed furniture can be looked at where they are.
  void SetRoisOnly(bool rois_only);

  /// The renderer string of the context (for logs).
  const std::string& renderer() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace articover::gpu
