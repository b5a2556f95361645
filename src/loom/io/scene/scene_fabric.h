#pragma once

// Internal to loom_io: the scene builder for two-scale fabrics (Loom's bsdf `fabric`) and
// the warp and weft bsdfs of a patch or fabric. Not part of the module's interface.

#include <array>

#include <loom/io/scene/scene_properties.h>
#include <loom/io/scene/scene_xml.h>
#include <loom/render/fabric_desc.h>

namespace loom::io::plugins {

/// \brief The Error for the `fabric` \p bsdf on \p shape, which is not a triangle mesh
/// (\p mesh false) or is one without UVs.
[[noreturn]] void fabric_needs_uvs(const SceneObject& shape, const SceneObject& bsdf,
                                   bool mesh);

/// \brief The patch of the `fabric` \p bsdf: the plies of its loom.patch/1 file as
/// strands in patch space, z scaled by `height_scale` (render::fabric_desc), and the UV
/// size of one patch (`patch_u`, `patch_v`; both 0 where neither is given: the patch is
/// to be placed at its own size, render::size_on). The materials are left to the caller.
render::FabricDesc fabric_patch(const SceneObject& bsdf);

/// \brief The bsdfs of the warp and weft yarns of \p owner (a `patch` shape or a
/// `fabric` bsdf): its bsdfs named "warp" and "weft", each defaulting to the unnamed one
/// (null if there is none).
std::array<ObjectPtr, 2> patch_bsdfs(const SceneObject& owner);

}  // namespace loom::io::plugins
