#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <variant>
#include <vector>

#include <loom/render/fabric_desc.h>
#include <loom/render/image.h>
#include <loom/render/light.h>
#include <loom/render/material.h>
#include <loom/render/shape_data.h>

namespace loom::render {

/// \brief One object of the scene in world space: its geometry, its material (an index
/// into Scene::materials) and, for an area emitter, the radiance it emits.
struct Shape {
    std::variant<TriangleMesh, CurveSet, Sphere> geometry;
    int material = 0;
    RGB emitted{0};  ///< uniform radiance leaving the front side (area emitters only)
    /// A triangle mesh with UVs carrying a woven fabric (index into Scene::fabrics),
    /// rendered at two scales; -1 for an ordinary shape.
    int fabric = -1;
    bool is_emitter() const { return !emitted.is_black(); }
};

/// Pixel reconstruction filters (Mitsuba's rfilter `box` and `gaussian`).
enum class PixelFilter {
    Box,       ///< one pixel wide
    Gaussian,  ///< standard deviation 0.5 pixel, truncated at 2 pixels (Mitsuba's)
};

/// \brief A pinhole camera (Mitsuba's `perspective`): it looks along +z of \p to_world
/// with +y up and +x to the left of the image (Mitsuba's right-handed camera).
struct CameraDesc {
    Eigen::Matrix4d to_world = Eigen::Matrix4d::Identity();
    double fov_deg = 40;  ///< full field of view along fov_axis
    bool fov_along_x = true;
    int width = 256, height = 256;
    PixelFilter filter = PixelFilter::Gaussian;
};

/// \brief Everything a render needs, in memory, already in world space (io/ builds it
/// from a scene file; the renderer never parses).
struct Scene {
    CameraDesc camera;
    int spp = 16;
    std::uint64_t seed = 0;  ///< of the sampler
    /// Longest path in vertices, Mitsuba's convention: 1 shows emitters only, 2 adds
    /// direct lighting; -1 is unbounded.
    int max_depth = -1;
    int rr_depth = 5;  ///< Russian roulette from this depth on
    std::vector<Shape> shapes;
    std::vector<Material> materials;
    std::vector<Light> lights;  ///< point, directional and environment lights
    std::vector<FabricDesc> fabrics;
};

}  // namespace loom::render
