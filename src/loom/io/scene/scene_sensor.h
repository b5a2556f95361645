#pragma once

// Internal to loom_io: the scene builders for the integrator and the sensor's film,
// sampler and field of view. Not part of the module's interface.

#include <loom/io/scene/scene_xml.h>
#include <loom/render/scene.h>

namespace loom::io::plugins {

/// `path`: max_depth (default -1, unbounded) and rr_depth (default 5).
void apply_integrator(const SceneObject& integrator, render::Scene& scene);

/// `hdrfilm` (Mitsuba's defaults 768 x 576, gaussian filter when \p film is null).
void apply_film(const SceneObject* film, render::CameraDesc& camera);

/// `independent` (Mitsuba's defaults 4 samples, seed 0, when \p sampler is null).
void apply_sampler(const SceneObject* sampler, render::Scene& scene);

/// \brief Mitsuba's field-of-view rule: `fov` along `fov_axis`, or else `focal_length`
/// (along the diagonal); a diagonal field of view becomes the horizontal one.
void apply_fov(const SceneObject& sensor, render::CameraDesc& camera);

}  // namespace loom::io::plugins
