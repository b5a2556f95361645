#include <cmath>

#include <gtest/gtest.h>

#include <loom/core/rng.h>
#include <loom/render/direct_lighting.h>
#include <loom/render/emitters.h>

namespace loom::render {
namespace {

/// A diffuse triangle in the plane z = 0 (normal +z) reaching 100 beyond the origin
/// on every side, reflectance 0.5.
Scene diffuse_plane() {
    Scene s;
    s.materials.push_back(Diffuse{RGB(0.5f)});
    const TriangleMesh m{
        {{-100, -100, 0}, {300, -100, 0}, {-100, 300, 0}}, {}, {}, {{0, 1, 2}}};
    s.shapes.push_back({m, 0, RGB(0)});
    return s;
}

/// The vertex a ray straight down onto the plane's centre reaches.
PathVertex centre(const TwoScaleWalk& walk, WalkRay& ray) {
    ray = {{0, 0, 1}, {0, 0, -1}, std::nullopt};
    return walk.next(ray);
}

// A point light at height 2 above the plane: one light sample is exact, E = I / d^2 and
// the diffuse plane reflects albedo / pi of it.
TEST(DirectLighting, PointLightOnADiffusePlaneIsTheInverseSquareLaw) {
    Scene s = diffuse_plane();
    s.lights.push_back(PointLight{{0, 0, 2}, RGB(4)});
    const TwoScaleWalk walk(s);
    const DirectLighting lights(s, walk);
    WalkRay ray;
    const PathVertex v = centre(walk, ray);
    ASSERT_EQ(v.kind, PathVertex::Kind::Surface);
    Rng rng(1, 0);
    const RGB l = lights.estimate(ray, v.point, *v.material, -ray.d, RGB(2), rng);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(l[k], 2 * 0.5 / Pi * 4 / 4, 1e-5);
    // Below the plane the light is hidden by it.
    ray = {{0, 0, -1}, {0, 0, 1}, std::nullopt};
    const PathVertex under = walk.next(ray);
    EXPECT_TRUE(lights.estimate(ray, under.point, *under.material, -ray.d, RGB(1), rng)
                    .is_black());
}

// Under a constant environment of radiance 1 the plane reflects its albedo 0.5. Light
// sampling and material sampling each see part of it; with their power-heuristic
// weights the two sum to the whole.
TEST(DirectLighting, LightAndMaterialSamplesSumToTheAlbedoUnderAConstantSky) {
    Scene s = diffuse_plane();
    s.lights.push_back(ConstantLight{RGB(1)});
    const TwoScaleWalk walk(s);
    const DirectLighting lights(s, walk);
    WalkRay ray;
    const PathVertex v = centre(walk, ray);
    ASSERT_EQ(v.kind, PathVertex::Kind::Surface);
    const Vec3f wo = -ray.d;
    Rng rng(2, 0);
    double by_light = 0, by_material = 0;
    const int n = 200000;
    for (int i = 0; i < n; ++i) {
        by_light += lights.estimate(ray, v.point, *v.material, wo, RGB(1), rng)[0];
        const float uc = rng.uniform_float();
        const Point2f u{rng.uniform_float(), rng.uniform_float()};
        const auto bs = sample(*v.material, v.point.shading, wo, uc, u);
        if (!bs) continue;
        WalkRay out = ray;
        walk.spawn(out, v.point, bs->wi);
        if (walk.next(out).kind != PathVertex::Kind::Escaped) continue;
        by_material += bs->weight[0] * lights.emitters().environment(bs->wi)[0]
                       * lights.environment_weight(bs->wi, bs->pdf);
    }
    by_light /= n;
    by_material /= n;
    EXPECT_NEAR(by_light + by_material, 0.5, 0.005);
    // Both strategies carry a real share (the cosine-weighted one the larger).
    EXPECT_GT(by_light, 0.05);
    EXPECT_GT(by_material, by_light);
    // A camera ray (or a delta bounce) sees the sky unweighted.
    EXPECT_EQ(lights.environment_weight({0, 0, 1}, 0), 1.0f);
}

/// A one-sided emitting square of side 1 at height 5 above (x, 0), facing down.
Shape emitting_square(float x, float radiance) {
    const TriangleMesh m{{{x - 0.5f, -0.5f, 5},
                          {x - 0.5f, 0.5f, 5},
                          {x + 0.5f, 0.5f, 5},
                          {x + 0.5f, -0.5f, 5}},
                         {},
                         {},
                         {{0, 1, 2}, {0, 2, 3}}};
    return {m, 0, RGB(radiance)};
}

// Next-event estimation picks each emitter in proportion to its power: two equal squares
// of radiance 1 and 3 a quarter and three quarters of the time; a black sky never. With
// a sky, every sample's density is the one the MIS weights use for that emitter.
TEST(Emitters, AreChosenByTheirPower) {
    Scene s = diffuse_plane();
    s.shapes.push_back(emitting_square(-5, 1));
    s.shapes.push_back(emitting_square(5, 3));
    s.lights.push_back(ConstantLight{RGB(0)});
    const Emitters dark(s);
    Rng rng(3, 0);
    const int n = 100000;
    int left = 0, sky = 0;
    for (int i = 0; i < n; ++i) {
        const auto e = dark.sample({0, 0, 0}, rng.uniform_float(),
                                   {rng.uniform_float(), rng.uniform_float()});
        ASSERT_TRUE(e);
        sky += std::isinf(e->distance);
        left += e->wi.x < 0;
    }
    EXPECT_EQ(sky, 0);
    EXPECT_NEAR(double(left) / n, 0.25, 0.005);

    s.lights[0] = ConstantLight{RGB(1e-4f)};
    const Emitters lit(s);
    const Point3f p(0.5f, 0.25f, 0);
    for (int i = 0; i < 2000; ++i) {
        const auto e = lit.sample(p, rng.uniform_float(),
                                  {rng.uniform_float(), rng.uniform_float()});
        ASSERT_TRUE(e);
        if (std::isinf(e->distance)) {
            ++sky;
            EXPECT_FLOAT_EQ(e->pdf, lit.environment_pdf(e->wi));
        } else {
            const int shape = e->wi.x < 0 ? 1 : 2;
            EXPECT_NEAR(e->pdf,
                        lit.area_pdf(shape, p, p + e->wi * e->distance, {0, 0, -1}),
                        1e-4f * e->pdf);
        }
    }
    EXPECT_GT(sky, 0);
}

}  // namespace
}  // namespace loom::render
