// Two-scale fabrics: Loom's bsdf `fabric` (a loom.patch/1 patch tiled over a triangle
// mesh's UVs), and the warp and weft bsdfs of a `patch` shape or a `fabric`.

#include <array>
#include <cstddef>
#include <filesystem>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <loom/core/error.h>
#include <loom/io/scene/scene_fabric.h>
#include <loom/io/scene/scene_properties.h>
#include <loom/io/scene/scene_shapes.h>
#include <loom/io/schemas/patch_json.h>

namespace loom::io::plugins {

[[noreturn]] void fabric_needs_uvs(const SceneObject& shape, const SceneObject& bsdf,
                                   bool mesh) {
    fail(shape, fmt::format("{} {}; bsdf 'fabric' ({}) needs a triangle mesh with one UV "
                            "per vertex (obj with vt, ply with u and v, rectangle, "
                            "cylinder)",
                            shape.label(), mesh ? "has no UVs" : "is not a triangle mesh",
                            bsdf.where.str()));
}

render::FabricDesc fabric_patch(const SceneObject& bsdf) {
    // Both UV extents, or neither (the patch is then sized on each mesh, size_on).
    const bool given_u = bsdf.find("patch_u") != nullptr,
               given_v = bsdf.find("patch_v") != nullptr;
    if (given_u != given_v)
        fail(bsdf, fmt::format("{} gives {} without {}: both, or neither to place the "
                               "patch at its own size in mm on the mesh",
                               bsdf.label(), given_u ? "patch_u" : "patch_v",
                               given_u ? "patch_v" : "patch_u"));
    const float patch_u = given_u ? float(positive_float(bsdf, "patch_u")) : 0;
    const float patch_v = given_v ? float(positive_float(bsdf, "patch_v")) : 0;
    const double height_scale = bsdf.get_float("height_scale", 1);
    if (!(height_scale > 0 && height_scale <= render::k_max_height_scale))
        throw Error(fmt::format("height_scale = {} of {} is outside (0, {}]",
                                height_scale, bsdf.label(), render::k_max_height_scale),
                    where_of(bsdf, "height_scale"));
    const std::filesystem::path path = existing_file(bsdf);
    const PatchFile patch = read_patch_file(path);
    if (!(patch.a.x() > 0 && patch.a.y() == 0 && patch.a.z() == 0 && patch.b.x() == 0
          && patch.b.y() > 0 && patch.b.z() == 0))
        throw Error(
            fmt::format("{} needs a patch with lattice a = (ax, 0, 0) and b = (0, "
                        "by, 0), ax, by > 0; '{}' has a = ({}), b = ({})",
                        bsdf.label(), path.string(), fmt::join(patch.a, ", "),
                        fmt::join(patch.b, ", ")),
            where_of(bsdf, "filename"));
    std::vector<render::FabricPly> plies;
    for (const PatchPly& ply : patch.plies) {
        render::FabricPly& strand =
            plies.emplace_back(render::FabricPly{ply.warp, ply.radius, {}});
        for (const auto& q : ply.control) strand.control.emplace_back(q[0], q[1], q[2]);
    }
    render::FabricDesc f = render::fabric_desc(patch.a, patch.b, plies, height_scale);
    f.patch_u = patch_u;
    f.patch_v = patch_v;
    return f;
}

std::array<ObjectPtr, 2> patch_bsdfs(const SceneObject& owner) {
    std::array<ObjectPtr, 3> by_role;  // warp, weft, unnamed
    for (const ObjectPtr& bsdf : owner.children_of("bsdf")) {
        const int role = bsdf->name == "warp" ? 0 : bsdf->name == "weft" ? 1 : 2;
        if (role == 2 && !bsdf->name.empty())
            fail(*bsdf,
                 fmt::format("a bsdf inside {} is named 'warp', 'weft' or nothing, "
                             "not '{}'",
                             owner.label(), bsdf->name));
        if (by_role[std::size_t(role)])
            fail(*bsdf,
                 fmt::format("a second bsdf for the same yarns of {}", owner.label()));
        by_role[std::size_t(role)] = bsdf;
    }
    return {by_role[0] ? by_role[0] : by_role[2], by_role[1] ? by_role[1] : by_role[2]};
}

}  // namespace loom::io::plugins
