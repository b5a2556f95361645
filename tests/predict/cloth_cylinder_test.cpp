// The cloth scene built as values (predict/cloth_cylinder.h) against its twin,
// scenes/fabric_cylinder.xml, loaded with the defines `loom predict` once gave it: the
// same scene to the bit, the same pixels.

#include <filesystem>
#include <string>
#include <variant>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <loom/io/scene/scene_build.h>
#include <loom/io/scene/yarn_bsdfs.h>
#include <loom/io/schemas/fit_json.h>
#include <loom/io/schemas/patch_json.h>
#include <loom/math/scalar.h>
#include <loom/predict/cloth_cylinder.h>
#include <loom/predict/predict.h>
#include <loom/render/path_tracer.h>
#include <loom/yarn/weave.h>

#include "support/temp_dir.h"

namespace loom::predict {
namespace {

namespace fs = std::filesystem;

const fs::path k_scenes = fs::path(LOOM_SOURCE_DIR) / "scenes";

/// A quickly relaxed twill patch and a dyed thread, with the cylinder's scene both ways.
struct Twins {
    test::TempDir dir{"cloth_cylinder"};
    ClothCylinder cylinder;
    yarn::Weave weave;
    fiber::ThreadParams<double, 3> thread;
    io::SceneDefines defines;

    Twins() {
        cylinder.res = 24;
        cylinder.spp = 2;
        yarn::WeaveOptions options;
        options.layout.flatness = 0.6;
        options.relax.max_iterations = 100;
        weave = yarn::weave(yarn::builtin_draft("twill:2/1"), options);
        thread = io::read_thread_file(k_scenes / "thread_sim3d.json");
        thread.sigma_a = Spectrum<double, 3>(0.1234567891, 0.6, 1.4);
        // What `loom predict` wrote and passed to the scene file.
        const fs::path patch = dir.write(
            "patch.json",
            io::patch_to_json(weave.patch, weave.plies, weave.relax, {}).dump() + "\n");
        const fs::path thread_file =
            dir.write("thread.json", io::thread_to_json(thread, {}).dump(2) + "\n");
        const std::string sigma = fmt::format("{}, {}, {}", thread.sigma_a[0],
                                              thread.sigma_a[1], thread.sigma_a[2]);
        defines = {{"patch", patch.string()},
                   {"thread", thread_file.string()},
                   {"warp_sigma", sigma},
                   {"weft_sigma", sigma},
                   {"spp", std::to_string(cylinder.spp)},
                   {"res", std::to_string(cylinder.res)}};
    }

    render::Scene values(const render::Material& warp,
                         const render::Material& weft) const {
        return cloth_scene(cylinder, cylinder_fabric(cylinder, weave.patch, weave.plies),
                           warp, weft);
    }
    render::Scene xml(const io::SceneDefines& more = {}) const {
        io::SceneDefines d = defines;
        for (const auto& [k, v] : more) d[k] = v;
        return io::load_scene(k_scenes / "fabric_cylinder.xml", d);
    }
};

void expect_same_mesh(const render::TriangleMesh& a, const render::TriangleMesh& b) {
    EXPECT_EQ(a.positions, b.positions);
    EXPECT_EQ(a.normals, b.normals);
    EXPECT_EQ(a.uvs, b.uvs);
    EXPECT_EQ(a.triangles, b.triangles);
}

void expect_same_curves(const render::CurveSet& a, const render::CurveSet& b) {
    EXPECT_EQ(a.points, b.points);
    EXPECT_EQ(a.radii, b.radii);
    EXPECT_EQ(a.strand_begin, b.strand_begin);
}

void expect_same_pixels(const render::Scene& a, const render::Scene& b) {
    const render::Image x = render::render(a, {.seed = 1, .progress = false}).image;
    const render::Image y = render::render(b, {.seed = 1, .progress = false}).image;
    ASSERT_EQ(x.pixels.size(), y.pixels.size());
    double sum = 0;
    for (std::size_t i = 0; i < x.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            EXPECT_EQ(x.pixels[i][c], y.pixels[i][c]) << "pixel " << i;
            sum += x.pixels[i][c];
        }
    EXPECT_GT(sum, 0);  // something is lit
}

TEST(ClothCylinder, IsTheSceneFileBitForBit) {
    const Twins t;
    const render::Material thread = thread_material(t.thread);
    const render::Scene v = t.values(thread, thread), x = t.xml();
    EXPECT_EQ(v.camera.to_world, x.camera.to_world);
    EXPECT_EQ(v.camera.fov_deg, x.camera.fov_deg);
    EXPECT_EQ(v.camera.fov_along_x, x.camera.fov_along_x);
    EXPECT_EQ(v.camera.width, x.camera.width);
    EXPECT_EQ(v.camera.height, x.camera.height);
    EXPECT_EQ(v.camera.filter, x.camera.filter);
    EXPECT_EQ(v.spp, x.spp);
    EXPECT_EQ(v.seed, x.seed);
    EXPECT_EQ(v.max_depth, x.max_depth);
    EXPECT_EQ(v.rr_depth, x.rr_depth);
    ASSERT_EQ(v.shapes.size(), x.shapes.size());
    for (std::size_t s = 0; s < v.shapes.size(); ++s) {
        expect_same_mesh(std::get<render::TriangleMesh>(v.shapes[s].geometry),
                         std::get<render::TriangleMesh>(x.shapes[s].geometry));
        EXPECT_EQ(v.shapes[s].material, x.shapes[s].material);
        EXPECT_EQ(v.shapes[s].emitted, x.shapes[s].emitted);
        EXPECT_EQ(v.shapes[s].fabric, x.shapes[s].fabric);
    }
    EXPECT_EQ(v.materials.size(), x.materials.size());
    ASSERT_EQ(v.lights.size(), x.lights.size());
    EXPECT_EQ(std::get<render::ConstantLight>(v.lights[0]).radiance,
              std::get<render::ConstantLight>(x.lights[0]).radiance);
    ASSERT_EQ(v.fabrics.size(), 1u);
    ASSERT_EQ(x.fabrics.size(), 1u);
    const render::FabricDesc &fv = v.fabrics[0], &fx = x.fabrics[0];
    expect_same_curves(fv.warp, fx.warp);
    expect_same_curves(fv.weft, fx.weft);
    EXPECT_EQ(fv.ax, fx.ax);
    EXPECT_EQ(fv.by, fx.by);
    EXPECT_EQ(fv.patch_u, fx.patch_u);
    EXPECT_EQ(fv.patch_v, fx.patch_v);
    EXPECT_EQ(fv.warp_material, fx.warp_material);
    EXPECT_EQ(fv.weft_material, fx.weft_material);
    expect_same_pixels(v, x);
}

// The reference yarns read from a yarns file are the ones the scene file includes.
// One patch lies on the cylinder at its own size: its lattice in mm of the 64-sided
// tube's circumference (0.04 % short of 2 pi r) and of its height.
TEST(ClothCylinder, ThePatchLiesAtItsOwnSize) {
    const Twins t;
    const render::FabricDesc f =
        cylinder_fabric(t.cylinder, t.weave.patch, t.weave.plies);
    const double around = 2 * Pi * t.cylinder.radius;
    EXPECT_NEAR(f.patch_u * around, t.weave.patch.lattice_a.x(),
                1e-3 * t.weave.patch.lattice_a.x());
    EXPECT_GT(f.patch_u * around, t.weave.patch.lattice_a.x());  // chords are shorter
    EXPECT_NEAR(f.patch_v * t.cylinder.height, t.weave.patch.lattice_b.y(), 1e-5);
}

TEST(ClothCylinder, ReferenceYarnsAreTheIncludedOnes) {
    const Twins t;
    const fs::path yarns = k_scenes / "capture" / "truth_yarns.xml";
    const auto [warp, weft] = io::read_yarn_bsdfs(yarns);
    expect_same_pixels(t.values(warp, weft), t.xml({{"yarns", yarns.string()}}));
}

}  // namespace
}  // namespace loom::predict
