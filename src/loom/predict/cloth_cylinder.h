#pragma once

#include <Eigen/Core>
#include <vector>

#include <loom/render/fabric_desc.h>
#include <loom/render/material.h>
#include <loom/render/scene.h>
#include <loom/yarn/patch_plies.h>

namespace loom::predict {

/// \brief The scene `loom predict` shows its cloth in: woven cloth wrapped around a
/// cylinder (or laid flat), lit by a square area light to the left of the camera and a
/// dim sky. These values are scenes/fabric_cylinder.xml's (its twin as an example scene,
/// which the tests hold to the same pixels); lengths in mm.
struct ClothCylinder {
    double radius = 30, height = 80;  ///< the open cylinder, its axis z, centred at 0
    int res = 384, spp = 64;          ///< square image size and samples per pixel
    int max_depth = 24;
    Eigen::Vector3d eye{0, -160, 30}, target{0, 0, 0}, up{0, 0, 1};
    double fov_deg = 32;  ///< along x
    /// The area light: the square [-1, 1]^2 scaled by light_scale, turned light_tilt_deg
    /// about x, then light_turn_deg about z, then moved to light_position.
    double light_scale = 15, light_tilt_deg = -90, light_turn_deg = -35;
    Eigen::Vector3d light_position{-90, -130, 50};
    float light_radiance = 200, sky_radiance = 0.03f;
    /// A flat swatch instead of the tube: the rectangle 2 radius wide and height high in
    /// the plane y = 0, facing the camera (loom serve's flat view).
    bool flat = false;
};

/// \brief The fabric of a woven patch (render::fabric_from_patch, height scale 1) at its
/// own size on \p cylinder: one patch spans its lattice in mm of the tube's circumference
/// (u) and height (v), render::size_on the tube's UV scale, as the scene file's `fabric`
/// without patch_u and patch_v. Materials are left at their defaults.
render::FabricDesc cylinder_fabric(const ClothCylinder& cylinder,
                                   const yarn::Patch& patch,
                                   const std::vector<yarn::PliedYarn>& plies);

/// \brief The cloth scene of \p cylinder: \p fabric over the cylinder's UVs (u = angle /
/// 2 pi, v along the axis) with the fiber materials \p warp and \p weft. Shapes,
/// materials and lights come in the order scenes/fabric_cylinder.xml gives them: the
/// light's rectangle (Mitsuba's default diffuse, material 0), then the cylinder (warp 1,
/// weft 2), and the sky.
render::Scene cloth_scene(const ClothCylinder& cylinder, render::FabricDesc fabric,
                          const render::Material& warp, const render::Material& weft);

}  // namespace loom::predict
