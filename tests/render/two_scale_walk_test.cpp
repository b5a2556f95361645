#include <cmath>

#include <gtest/gtest.h>

#include <loom/core/rng.h>
#include <loom/math/sampling.h>
#include <loom/render/two_scale_walk.h>
#include <loom/yarn/patch.h>
#include <loom/yarn/patch_plies.h>
#include <loom/yarn/weave_draft.h>

namespace loom::render {
namespace {

/// An n x n cloth of an unrelaxed 2/1 twill in the plane z = 0, two-scale (UVs one unit
/// per patch, x along u, so patch space is world space modulo the lattice) and as brute
/// force (the patch tiled as curves); warp material 0, weft 1 in both.
struct Cloths {
    FabricDesc fabric;
    Scene two, brute;
};

Cloths twill_cloths(int n) {
    const yarn::Patch patch =
        yarn::initial_patch(yarn::builtin_draft("twill:2/1"), yarn::PatchLayout{});
    Cloths c;
    c.fabric = fabric_from_patch(patch, yarn::ply_patch(patch, yarn::PlyLayout{}));
    c.fabric.warp_material = 0;
    c.fabric.weft_material = 1;
    const FiberMaterial fiber{
        fiber::ChiangBcsdf<Float, 3>(fiber::ChiangParams<Float, 3>{})};
    for (Scene* s : {&c.two, &c.brute}) s->materials = {fiber, fiber};
    TriangleMesh mesh;
    const float w = float(n) * c.fabric.ax, h = float(n) * c.fabric.by;
    mesh.positions = {{0, 0, 0}, {w, 0, 0}, {w, h, 0}, {0, h, 0}};
    mesh.uvs = {{0, 0}, {float(n), 0}, {float(n), float(n)}, {0, float(n)}};
    mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
    c.two.shapes.push_back({mesh, 0, RGB(0), 0});
    c.two.fabrics.push_back(c.fabric);
    c.brute.shapes.push_back({tiled(c.fabric.warp, c.fabric, n, n), 0, RGB(0)});
    c.brute.shapes.push_back({tiled(c.fabric.weft, c.fabric, n, n), 1, RGB(0)});
    return c;
}

/// A unit direction with |z| >= 0.3 on the side \p side of the cloth.
Vec3f steep_direction(Rng& rng, float side) {
    const float cos_theta = 0.3f + 0.7f * rng.uniform_float();
    const float phi = 2 * float(Pi) * rng.uniform_float();
    const float sin_theta = std::sqrt(1 - cos_theta * cos_theta);
    return {sin_theta * std::cos(phi), sin_theta * std::sin(phi), side * cos_theta};
}

/// How a walk's vertex and the brute-force first hit along the same ray compare.
struct Agreement {
    int compared = 0, hits = 0, mismatches = 0;
};

/// Compares \p got (from walk.next, \p ray its ray after the call) with the brute-force
/// hit of \p o + t \p d in \p brute; returns the brute-force hit point if both hit the
/// same yarn at the same place.
std::optional<HitPoint> compare(const PathVertex& got, const WalkRay& ray,
                                const Cloths& c, const Accel& brute, const Point3f& o,
                                const Vec3f& d, Agreement& a) {
    ++a.compared;
    const std::optional<Hit> hit = brute.intersect(o, d, 0, float(Infinity));
    if (!hit) {
        a.mismatches += got.kind != PathVertex::Kind::Escaped;
        return std::nullopt;
    }
    const HitPoint expected = make_hit_point(c.brute, brute, *hit, o, d);
    const Point3f q = o + d * hit->t;
    const bool same =
        got.kind == PathVertex::Kind::Yarn && ray.micro
        && got.material == &c.two.materials[std::size_t(hit->shape)]
        && std::abs(std::remainder(ray.micro->local.p.x - q.x, c.fabric.ax)) < 1e-3f
        && std::abs(std::remainder(ray.micro->local.p.y - q.y, c.fabric.by)) < 1e-3f
        && std::abs(ray.micro->local.p.z - q.z) < 1e-3f
        && dot(got.point.shading.frame.x, expected.shading.frame.x) > 0.999f
        && dot(got.point.ng, expected.ng) > 0.999f;
    ++a.hits;
    a.mismatches += !same;
    if (!same) return std::nullopt;
    return expected;
}

// The walk's vertices through the one stored patch (entering the slab from either side,
// a bounce from a yarn vertex, the way back to the macro scene) are the first hits of
// the same rays in the tiled cloth, and its shadow rays see what brute force sees.
TEST(TwoScaleWalk, VerticesAndVisibilityMatchTheTiledCloth) {
    const int n = 24;
    const Cloths c = twill_cloths(n);
    const TwoScaleWalk walk(c.two);
    const Accel brute(c.brute);
    Rng rng(7, 0);
    Agreement first, second;
    int shadows = 0, shadow_mismatches = 0, blocked = 0;
    for (int i = 0; i < 2000; ++i) {
        // From 2 units above or below the middle of the cloth, towards it.
        const float side = i % 2 ? 1.0f : -1.0f;
        const Point3f o(float(n / 2) * c.fabric.ax + c.fabric.ax * rng.uniform_float(),
                        float(n / 2) * c.fabric.by + c.fabric.by * rng.uniform_float(),
                        2 * side);
        const Vec3f d = steep_direction(rng, -side);
        WalkRay ray{o, d, std::nullopt};
        const PathVertex v = walk.next(ray);
        const std::optional<HitPoint> at = compare(v, ray, c, brute, o, d, first);
        if (!at) continue;
        // A shadow ray from the vertex.
        const Vec3f w = steep_direction(rng, rng.uniform_float() < 0.5f ? 1.0f : -1.0f);
        const bool open = !brute.occluded(spawn_origin(*at, w), w, 0, float(Infinity));
        ++shadows;
        blocked += !open;
        shadow_mismatches += walk.visible(ray, v.point, w, float(Infinity)) != open;
        // A bounce along w: the next vertex.
        walk.spawn(ray, v.point, w);
        const PathVertex next = walk.next(ray);
        compare(next, ray, c, brute, spawn_origin(*at, w), w, second);
    }
    EXPECT_GT(first.hits, 1000);
    EXPECT_GT(second.hits, 100);
    EXPECT_GT(blocked, 100);
    EXPECT_GT(shadows - blocked, 100);
    // Rays grazing a yarn may round to either side of it in the two geometries.
    EXPECT_LE(first.mismatches, first.compared / 100);
    EXPECT_LE(second.mismatches, second.compared / 50);
    EXPECT_LE(shadow_mismatches, shadows / 50);
}

}  // namespace
}  // namespace loom::render
