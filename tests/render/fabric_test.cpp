#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>

#include <gtest/gtest.h>

#include <loom/core/error.h>
#include <loom/core/rng.h>
#include <loom/math/sampling.h>
#include <loom/render/camera.h>
#include <loom/render/path_tracer.h>
#include <loom/yarn/relax.h>

namespace loom::render {
namespace {

/// A relaxed plain weave (one repeat, 2 x 2 mm, 2 plies per yarn) as a fabric.
FabricDesc plain_fabric(float height_scale = 1) {
    yarn::PatchLayout layout;
    yarn::Patch patch = yarn::initial_patch(yarn::builtin_draft("plain"), layout);
    yarn::relax(patch, yarn::RelaxParams{});
    return fabric_from_patch(patch, yarn::ply_patch(patch, yarn::PlyLayout{}),
                             height_scale);
}

/// The brute-force twin of a fabric: the patch tiled n x n as curves, warp then weft.
Scene tiled_scene(const FabricDesc& f, int n) {
    Scene s;
    s.materials.push_back(Diffuse{});
    s.shapes.push_back({tiled(f.warp, f, n, n), 0, RGB(0)});
    s.shapes.push_back({tiled(f.weft, f, n, n), 0, RGB(0)});
    return s;
}

// A ray leaving the patch sideways continues in the neighbouring copy: the walk through
// the one stored patch finds the same first hit as brute-force tiled geometry, for rays
// from above at every angle down to grazing (which cross many cells).
TEST(Fabric, WalkingTheStoredPatchMatchesTheTiledGeometry) {
    const FabricDesc f = plain_fabric();
    const MicroPatch patch(f);
    const int n = 40;
    const Scene brute = tiled_scene(f, n);
    const Accel accel(brute);
    Rng rng(3, 0);
    int compared = 0, crossings = 0;
    for (int i = 0; i < 3000; ++i) {
        // Start on the slab's top face above the middle of the tiled cloth.
        const Point3f o(n / 2 * f.ax + f.ax * rng.uniform_float(),
                        n / 2 * f.by + f.by * rng.uniform_float(), patch.z_max());
        const float cos_theta = 0.02f + 0.98f * rng.uniform_float();
        const float phi = 2 * float(Pi) * rng.uniform_float();
        const float sin_theta = std::sqrt(1 - cos_theta * cos_theta);
        const Vec3f d(sin_theta * std::cos(phi), sin_theta * std::sin(phi), -cos_theta);
        const std::optional<Hit> expected = accel.intersect(o, d, 0, float(Infinity));
        const MicroTrace got = patch.trace(o, d);
        if (!expected) {
            EXPECT_FALSE(got.hit) << i;
            continue;
        }
        // The brute-force hit must lie far enough from the tiled cloth's border.
        const Point3f q = o + d * expected->t;
        if (q.x < f.ax || q.y < f.by || q.x > (n - 1) * f.ax || q.y > (n - 1) * f.by)
            continue;
        ASSERT_TRUE(got.hit) << "ray " << i << " o " << o.x << "," << o.y << "," << o.z
                             << " d " << d.x << "," << d.y << "," << d.z << " t "
                             << expected->t << " q " << q.x << "," << q.y << "," << q.z
                             << " exit " << got.exit << " zmin " << patch.z_min();
        // The walk wraps its origin cell by cell: compare positions modulo the lattice.
        const Point3f wrapped = patch.wrap(q);
        EXPECT_NEAR(std::remainder(got.hit->p.x - wrapped.x, f.ax), 0, 1e-3f) << i;
        EXPECT_NEAR(std::remainder(got.hit->p.y - wrapped.y, f.by), 0, 1e-3f) << i;
        EXPECT_NEAR(got.hit->p.z, q.z, 1e-3f) << i;
        EXPECT_EQ(got.hit->warp, expected->shape == 0) << i;
        ++compared;
        crossings += std::abs(q.x - o.x) > f.ax || std::abs(q.y - o.y) > f.by;
    }
    EXPECT_GT(compared, 2000);
    EXPECT_GT(crossings, 100);  // many rays left their first cell
}

/// A square cloth of n x n patches in the plane z = 0 (corner at the origin), UVs one
/// unit per patch, carrying fabric 0.
TriangleMesh cloth(const FabricDesc& f, int n) {
    TriangleMesh m;
    const float w = float(n) * f.ax, h = float(n) * f.by;
    m.positions = {{0, 0, 0}, {w, 0, 0}, {w, h, 0}, {0, h, 0}};
    m.uvs = {{0, 0}, {float(n), 0}, {float(n), float(n)}, {0, float(n)}};
    m.triangles = {{0, 1, 2}, {0, 2, 3}};
    return m;
}

/// A camera 45 degrees above the middle of an n x n cloth, looking at its centre.
CameraDesc oblique_camera(const FabricDesc& f, int n, int size) {
    CameraDesc c;
    const Eigen::Vector3d target(n * f.ax / 2, n * f.by / 2, 0);
    c.to_world = look_at(target + Eigen::Vector3d(0, -20, 20), target, {0, 0, 1});
    c.fov_deg = 40;
    c.width = c.height = size;
    c.filter = PixelFilter::Box;
    return c;
}

fiber::Bcsdf yarn_fiber(RGB sigma_a) {
    fiber::ChiangParams<Float, 3> p;
    p.sigma_a = sigma_a;
    p.beta_m = 0.2f;
    p.beta_n = 0.5f;
    return fiber::ChiangBcsdf<Float, 3>(p);
}

Scene two_scale_scene(FabricDesc f, int n, int size, const fiber::Bcsdf& warp,
                      const fiber::Bcsdf& weft) {
    Scene s;
    s.camera = oblique_camera(f, n, size);
    s.materials = {FiberMaterial{warp}, FiberMaterial{weft}};
    f.warp_material = 0;
    f.weft_material = 1;
    s.shapes.push_back({cloth(f, n), 0, RGB(0), 0});
    s.fabrics.push_back(f);
    s.lights.push_back(ConstantLight{RGB(1)});
    return s;
}

// Supplement Fig. 11 at low resolution: a yarn plane under a constant environment,
// rendered two-scale and by brute force (the patch tiled as curves): the images agree
// within noise.
TEST(Fabric, TwoScaleMatchesBruteForceOnAYarnPlane) {
    const FabricDesc f = plain_fabric();
    const int n = 64;  // wider than the view: its pixels cover one to two patches
    const fiber::Bcsdf warp = yarn_fiber(RGB(0.2f, 0.8f, 1.5f)),
                       weft = yarn_fiber(RGB(1.2f, 0.5f, 0.1f));
    Scene two = two_scale_scene(f, n, 12, warp, weft);
    two.spp = 1024;
    two.max_depth = 32;
    Scene brute = tiled_scene(f, n);
    brute.camera = two.camera;
    brute.spp = two.spp;
    brute.max_depth = two.max_depth;
    brute.materials = {FiberMaterial{warp}, FiberMaterial{weft}};
    brute.shapes[1].material = 1;
    brute.lights = two.lights;
    const Image a = render(two, {.seed = 1, .progress = false}).image;
    const Image b = render(brute, {.seed = 2, .progress = false}).image;
    const Image c = render(brute, {.seed = 3, .progress = false}).image;
    // Mean relative difference per pixel and channel; the noise floor is that of two
    // brute-force renders with different seeds (about 4 % per pixel at 1024 spp).
    auto difference = [](const Image& x, const Image& y) {
        double sum = 0;
        for (std::size_t i = 0; i < x.pixels.size(); ++i)
            for (int k = 0; k < 3; ++k)
                sum += std::abs(x.pixels[i][k] - y.pixels[i][k]) / y.pixels[i][k];
        return sum / (3.0 * double(x.pixels.size()));
    };
    auto mean = [](const Image& x) {
        double sum = 0;
        for (const auto& p : x.pixels) sum += (p[0] + p[1] + p[2]) / 3;
        return sum / double(x.pixels.size());
    };
    EXPECT_LT(difference(a, b), 1.2 * difference(c, b));
    EXPECT_NEAR(mean(a) / mean(b), 1, 0.01);
    EXPECT_NEAR(mean(c) / mean(b), 1, 0.01);
    // The cloth is really there: darker than the sky.
    EXPECT_LT(mean(b), 0.8);
}

// A non-absorbing fabric sheet neither adds nor removes energy: it vanishes in the
// furnace, light passing through it and around its yarns included.
TEST(Fabric, NonAbsorbingSheetVanishesInTheFurnace) {
    const FabricDesc f = plain_fabric();
    const fiber::Bcsdf white = yarn_fiber(RGB(0));
    Scene s = two_scale_scene(f, 24, 8, white, white);
    s.spp = 256;
    const Image img = render(s, {.seed = 9, .progress = false}).image;
    double mean = 0;
    for (const auto& p : img.pixels) mean += (p[0] + p[1] + p[2]) / 3;
    mean /= double(img.pixels.size());
    EXPECT_NEAR(mean, 1, 0.02);
}

/// \brief The bytes of the strands of the 3 x 3 tiling of \p set around the cell [0, ax]
/// x [0, by] whose control points, grown by their radii, have bounds over the cell (a
/// B-spline lies in the hull of its control points): the curves the walk needs stored.
std::size_t cell_curve_bytes(const CurveSet& set, const FabricDesc& f) {
    const CurveSet around = tiled(set, f, 3, 3);  // copy (1, 1) is the cell's own
    std::size_t bytes = 0;
    for (std::size_t s = 0; s < around.strand_count(); ++s) {
        Eigen::AlignedBox2d bounds;
        for (std::uint32_t k = around.strand_begin[s]; k < around.strand_end(s); ++k) {
            const Eigen::Vector2d p(around.points[k].x - f.ax, around.points[k].y - f.by);
            bounds.extend(p - Eigen::Vector2d::Constant(around.radii[k]));
            bounds.extend(p + Eigen::Vector2d::Constant(around.radii[k]));
        }
        if (bounds.intersects(
                Eigen::AlignedBox2d(Eigen::Vector2d(0, 0), Eigen::Vector2d(f.ax, f.by))))
            bytes += (around.strand_end(s) - around.strand_begin[s])
                         * (sizeof(Point3<float>) + sizeof(float))
                     + sizeof(std::uint32_t);
    }
    return bytes;
}

// A higher crimp amplitude makes a thicker slab. The stored patch holds one period and
// the neighbours' strands that reach into it, however large the cloth it covers: more
// than the period alone (yarns cross the cell borders), far less than the 3 x 3 tiling.
TEST(Fabric, HeightScaleThickensTheSlabAndMemoryIsPerPatch) {
    const FabricDesc f = plain_fabric(1);
    const MicroPatch flat(f), tall(plain_fabric(2));
    EXPECT_GT(tall.z_max() - tall.z_min(), 1.2f * (flat.z_max() - flat.z_min()));
    const std::size_t expected =
        cell_curve_bytes(f.warp, f) + cell_curve_bytes(f.weft, f);
    EXPECT_EQ(flat.curve_bytes(), expected);
    const std::size_t period_points = f.warp.points.size() + f.weft.points.size();
    EXPECT_GT(flat.curve_bytes(),
              period_points * (sizeof(Point3<float>) + sizeof(float)));
    EXPECT_LT(flat.curve_bytes(),
              5 * period_points * (sizeof(Point3<float>) + sizeof(float)));
    EXPECT_GT(flat.embree_bytes(), 0u);
}

TEST(Fabric, BadFabricsAreRefused) {
    const FabricDesc f = plain_fabric();
    const fiber::Bcsdf white = yarn_fiber(RGB(0));
    Scene s = two_scale_scene(f, 4, 8, white, white);
    Scene no_uv = s;
    std::get<TriangleMesh>(no_uv.shapes[0].geometry).uvs.clear();
    EXPECT_THROW(PathTracer{no_uv}, Error);
    Scene surface = s;
    surface.materials[1] = Diffuse{};
    EXPECT_THROW(PathTracer{surface}, Error);
    Scene bad_size = s;
    bad_size.fabrics[0].patch_u = std::nanf("");
    EXPECT_THROW(PathTracer{bad_size}, Error);
    FabricDesc huge = f;
    huge.warp.points[0].z = 3.4e38f;
    EXPECT_THROW(MicroPatch{huge}, Error);
    EXPECT_THROW(plain_fabric(0), Error);
}

}  // namespace
}  // namespace loom::render
