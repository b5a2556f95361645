#include <cmath>

#include <gtest/gtest.h>

#include <loom/core/error.h>
#include <loom/core/parallel.h>
#include <loom/render/accel.h>
#include <loom/render/camera.h>
#include <loom/render/path_tracer.h>

#include "support/hair_ball.h"

namespace loom::render {
namespace {

/// A camera at (0, 0, z) looking at the origin (down -z), y up.
CameraDesc camera_at(float z, int size, double fov) {
    CameraDesc c;
    c.to_world = Eigen::Matrix4d::Identity();
    // Looking along -z with y up: local +z -> world -z, local +x (left) -> world +x... a
    // rotation of pi about y maps z -> -z and x -> -x (the image's left is world -x).
    c.to_world(0, 0) = -1;
    c.to_world(2, 2) = -1;
    c.to_world(2, 3) = z;
    c.width = c.height = size;
    c.fov_deg = fov;
    c.filter = PixelFilter::Box;
    return c;
}

Scene sphere_scene(Material m, int size = 24) {
    Scene s;
    s.camera = camera_at(4, size, 30);
    s.spp = 64;
    s.materials.push_back(std::move(m));
    s.shapes.push_back({Sphere{{0, 0, 0}, 1}, 0, RGB(0)});
    s.lights.push_back(ConstantLight{RGB(1)});
    return s;
}

/// Mean and largest deviation from \p expected over the pixels whose centre ray hits a
/// sphere of radius \p r at the origin seen by camera_at(4, ...) (margin: 1.5 pixels).
struct PixelStats {
    double mean = 0, worst = 0;
    int count = 0;
};
/// Calls \p f(x, y, o, d) with the ray o + t d through the centre of every pixel of
/// \p s's camera.
template <typename F>
void for_each_centre_ray(const Scene& s, const F& f) {
    const Camera cam(s.camera);
    for (int y = 0; y < s.camera.height; ++y)
        for (int x = 0; x < s.camera.width; ++x) {
            Point3f o;
            Vec3f d;
            cam.generate({float(x) + 0.5f, float(y) + 0.5f}, &o, &d);
            f(x, y, o, d);
        }
}

PixelStats over_sphere(const Image& img, const Scene& s, float r, double expected) {
    PixelStats st;
    for_each_centre_ray(s, [&](int x, int y, const Point3f& o, const Vec3f& d) {
        // Distance of the ray from the centre, with a margin for the pixel's extent.
        const Vec3f oc = o - Point3f(0, 0, 0);
        const float b = dot(oc, d);
        const float dist = std::sqrt(std::max(0.0f, length_squared(oc) - b * b));
        if (dist > r - 1.5f * 2 * 4 * std::tan(float(Pi) / 12) / float(img.width)) return;
        for (int c = 0; c < 3; ++c) {
            st.mean += img(x, y)[c];
            st.worst = std::max(st.worst, std::abs(img(x, y)[c] - expected));
        }
        ++st.count;
    });
    st.mean /= std::max(1, 3 * st.count);
    return st;
}

TEST(Camera, CentreRayLooksAlongTheCameraAxisAndLeftIsPlusX) {
    CameraDesc c = camera_at(4, 32, 40);
    Camera cam(c);
    Point3f o;
    Vec3f d;
    cam.generate({16, 16}, &o, &d);
    EXPECT_NEAR(o.z, 4, 1e-6);
    EXPECT_NEAR(d.z, -1, 1e-6);
    cam.generate({0, 16}, &o, &d);
    // The left edge of the image is local +x, which this camera maps to world -x, at
    // half the fov.
    EXPECT_NEAR(std::atan2(-d.x, -d.z), 20 * Pi / 180, 1e-5);
    cam.generate({16, 0}, &o, &d);
    EXPECT_GT(d.y, 0);  // the top row looks up
}

/// The message of the Error that \p f throws; a test failure if it throws none.
template <typename F>
std::string error_message(F f) {
    try {
        f();
    } catch (const Error& e) {
        return e.message();
    }
    ADD_FAILURE() << "no Error thrown";
    return "";
}

TEST(Camera, OriginsBeyondTheBoundAndSingularTransformsAreRefused) {
    // Embree asserts on ray origins beyond about 1.8e18: the camera keeps within 1e15.
    CameraDesc far = camera_at(4, 8, 40);
    far.to_world(0, 3) = 1e20;
    EXPECT_EQ(error_message([&] { Camera{far}; }),
              "the camera's origin (1e+20, 0, 4) is beyond +-1e+15, the largest world "
              "coordinate Loom renders");
    CameraDesc flat = camera_at(4, 8, 40);
    flat.to_world(1, 1) = 0;
    EXPECT_NE(error_message([&] { Camera{flat}; }).find("singular"), std::string::npos);
    // A scaled camera is fine, however large the scale: only directions are used.
    CameraDesc scaled = camera_at(4, 8, 40);
    scaled.to_world.topLeftCorner<3, 3>() *= 1e300;
    Camera cam(scaled);
    Point3f o;
    Vec3f d;
    cam.generate({4, 4}, &o, &d);
    EXPECT_NEAR(d.z, -1, 1e-6);
}

TEST(Accel, GeometryBeyondTheBoundIsRefusedBeforeEmbreeSeesIt) {
    Scene s = sphere_scene(Diffuse{});
    s.shapes.push_back(
        {TriangleMesh{{{0, 0, 0}, {-1e18f, 0, 0}, {0, 1, 0}}, {}, {}, {{0, 1, 2}}}, 0,
         RGB(0)});
    EXPECT_EQ(
        error_message([&] { PathTracer{s}; }),
        "a vertex at (-1e+18, 0, 0) is beyond +-1e+15, the largest world coordinate "
        "Loom renders");
    try {
        PathTracer{s};
    } catch (const Error& e) {
        EXPECT_EQ(e.where(), "shape 1");
    }
    Scene nan = sphere_scene(Diffuse{});
    std::get<Sphere>(nan.shapes[0].geometry).radius = std::nanf("");
    EXPECT_NE(error_message([&] { PathTracer{nan}; }).find("radius of nan"),
              std::string::npos);
    CurveSet curves;
    curves.points = {{0, 0, 0}, {1, 0, 0}, {2, 0, 3.4e38f}, {3, 0, 0}};
    curves.radii = {0.1f, 0.1f, 0.1f, 0.1f};
    curves.strand_begin = {0};
    EXPECT_NE(
        error_message([&] { check_geometry(curves, "curves"); }).find("a control point"),
        std::string::npos);
}

// A convex diffuse object under a uniform environment of radiance 1 reflects exactly its
// albedo: every bounce leaves to the environment.
TEST(PathTracer, DiffuseSphereUnderAConstantEnvironmentShowsItsAlbedo) {
    Scene s = sphere_scene(Diffuse{RGB(0.5f)});
    RenderResult r = render(s, {.seed = 3, .progress = false});
    PixelStats st = over_sphere(r.image, s, 1, 0.5);
    ASSERT_GT(st.count, 100);
    EXPECT_NEAR(st.mean, 0.5, 0.005);
    EXPECT_LT(st.worst, 0.1);
    EXPECT_NEAR(r.image(0, 0)[0], 1, 1e-6);  // the environment itself
}

// Non-absorbing glass neither adds nor removes energy: the sphere vanishes in the
// furnace (refraction in and out, total internal reflection inside).
TEST(PathTracer, DielectricSphereVanishesInTheFurnace) {
    Scene s = sphere_scene(Dielectric{1.5f});
    RenderResult r = render(s, {.seed = 5, .progress = false});
    PixelStats st = over_sphere(r.image, s, 1, 1.0);
    ASSERT_GT(st.count, 100);
    EXPECT_NEAR(st.mean, 1, 0.01);
    EXPECT_LT(st.worst, 0.12);
}

/// The directional albedo of \p c at cos theta_o = \p mu by midpoint quadrature of eval.
double conductor_albedo(const Conductor& c, float mu) {
    const Vec3f wo(std::sqrt(1 - mu * mu), 0, mu);
    const int n = 120;
    double sum = 0;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < 2 * n; ++j) {
            const double th = (i + 0.5) / n * Pi / 2, ph = (j + 0.5) / n * Pi;
            const Vec3f wi(float(std::sin(th) * std::cos(ph)),
                           float(std::sin(th) * std::sin(ph)), float(std::cos(th)));
            sum += c.eval(wo, wi)[0] * std::sin(th) * (Pi / 2 / n) * (Pi / n);
        }
    return sum;
}

// Under a uniform environment a mirror sphere is as bright as the environment, and a
// rough GGX sphere (F = 1) shows, pixel by pixel, the directional albedo that quadrature
// of its eval() gives (single scattering loses energy at all angles).
TEST(PathTracer, MirrorAndRoughConductorSpheresShowTheirAlbedo) {
    Scene mirror = sphere_scene(Conductor{});
    PixelStats m =
        over_sphere(render(mirror, {.seed = 1, .progress = false}).image, mirror, 1, 1.0);
    EXPECT_NEAR(m.mean, 1, 1e-5);

    Conductor rough;
    rough.alpha = 0.3f;
    Scene s = sphere_scene(rough);
    s.spp = 256;
    const Image img = render(s, {.seed = 1, .progress = false}).image;
    double rendered = 0, expected = 0;
    int count = 0;
    for_each_centre_ray(s, [&](int x, int y, const Point3f& o, const Vec3f& d) {
        const Vec3f oc = o - Point3f(0, 0, 0);
        const float b = dot(oc, d), c2 = length_squared(oc) - 1;
        const float disc = b * b - c2;
        if (disc < 0.2f) return;  // well inside the silhouette
        const Point3f p = o + d * (-b - std::sqrt(disc));
        const float mu = -dot(d, p - Point3f(0, 0, 0));
        rendered += img(x, y)[0];
        expected += conductor_albedo(rough, mu);
        ++count;
    });
    ASSERT_GT(count, 100);
    EXPECT_NEAR(rendered / count, expected / count, 0.01 * expected / count);
    EXPECT_LT(expected / count, 0.95);  // the loss is real, not a rounding
}

/// The square [-r, r]^2 in the plane z = 0, facing +z.
TriangleMesh floor_square(float r) {
    TriangleMesh m;
    m.positions = {{-r, -r, 0}, {r, -r, 0}, {r, r, 0}, {-r, r, 0}};
    m.triangles = {{0, 1, 2}, {0, 2, 3}};
    return m;
}

// A Lambertian square facing a point light: L = (rho / pi) I cos / d^2 at its centre.
TEST(PathTracer, DiffusePlaneUnderAPointLightMatchesTheInverseSquareLaw) {
    Scene s;
    s.camera = camera_at(4, 9, 2);
    s.spp = 16;
    s.materials.push_back(Diffuse{RGB(0.8f)});
    s.shapes.push_back({floor_square(1), 0, RGB(0)});
    s.lights.push_back(PointLight{{0, 0, 2}, RGB(3)});
    s.max_depth = 2;
    RenderResult r = render(s, {.progress = false});
    const double expected = 0.8 / Pi * 3 / 4;  // cos = 1 at the centre, d = 2
    EXPECT_NEAR(r.image(4, 4)[1], expected, 2e-3 * expected);
}

// An emitting quad seen through a diffuse bounce: MIS of light and material sampling
// gives the same expectation as the direct view of the emitter's irradiance.
TEST(PathTracer, AreaLightIlluminatesAPlaneAsTheFormFactorSays) {
    Scene s;
    s.camera = camera_at(0.5f, 5, 1);  // under the light, which faces down
    s.spp = 4096;
    s.max_depth = 2;
    s.materials.push_back(Diffuse{RGB(1.0f)});
    s.shapes.push_back({floor_square(5), 0, RGB(0)});
    // A disc-like small square light of side 0.2 facing down at height 1 -- pointing -z.
    TriangleMesh light;
    light.positions = {
        {-0.1f, -0.1f, 1}, {-0.1f, 0.1f, 1}, {0.1f, 0.1f, 1}, {0.1f, -0.1f, 1}};
    light.triangles = {{0, 1, 2}, {0, 2, 3}};
    s.shapes.push_back({light, 0, RGB(10)});
    RenderResult r = render(s, {.seed = 2, .progress = false});
    // Irradiance under a square of side a at height h (exact form factor of a
    // rectangle to a parallel point): E = L * 4 * atan(a^2/4 / (h sqrt(h^2 + a^2/2))).
    const double a = 0.2, h = 1;
    const double e = 10 * 4 * std::atan(a * a / 4 / (h * std::sqrt(h * h + a * a / 2)));
    const double expected = e / Pi;
    EXPECT_NEAR(r.image(2, 2)[0], expected, 0.03 * expected);
}

Scene hair_scene(float width, int curves, const fiber::Bcsdf& model) {
    Scene s;
    s.camera = camera_at(4, 24, 40);
    s.spp = 32;
    HairBallParams hp;
    hp.curves = curves;
    hp.width = width;
    s.materials.push_back(FiberMaterial{model});
    s.shapes.push_back({make_hair_ball(hp), 0, RGB(0)});
    s.lights.push_back(ConstantLight{RGB(1)});
    return s;
}

fiber::Bcsdf white_chiang() {
    fiber::ChiangParams<Float, 3> p;
    p.sigma_a = RGB(0);
    return fiber::ChiangBcsdf<Float, 3>(p);
}

// Issue 7's white furnace: non-absorbing Chiang curves under radiance 1 render to 1 on
// every pixel, through many bounces; with curves of radius 0.001 too, where shadow acne
// (NEE rays blocked by their own fiber) or lost transmission would darken them.
class HairFurnace : public testing::TestWithParam<float> {};

TEST_P(HairFurnace, NonAbsorbingFibersRenderToTheEnvironment) {
    const bool thin = GetParam() < 0.01f;
    Scene s = hair_scene(GetParam(), thin ? 20000 : 1500, white_chiang());
    s.spp = 128;  // the mean's noise: about 0.006 (thin) and 0.004 (thick)
    RenderResult r = render(s, {.seed = 7, .progress = false});
    // Over the pixels that see fibers (the background is exactly 1): the mean is 1
    // within 4 sigma of noise, and almost every pixel is within 0.3 of it (per-pixel
    // noise is about 0.1; shadow acne would darken most of them).
    double mean = 0;
    int count = 0, close = 0;
    for (const auto& p : r.image.pixels) {
        if (p[0] == 1 && p[1] == 1 && p[2] == 1) continue;
        bool near = true;
        for (int c = 0; c < 3; ++c) {
            mean += p[c];
            near = near && std::abs(p[c] - 1) < 0.3f;
        }
        close += near;
        ++count;
    }
    ASSERT_GT(count, 100);
    mean /= 3.0 * count;
    EXPECT_NEAR(mean, 1, 0.025);
    EXPECT_GT(close, 0.95 * count);
}

INSTANTIATE_TEST_SUITE_P(Width, HairFurnace, testing::Values(0.02f, 0.002f));

/// The mean over the pixels that see fibers (the background is exactly 1).
double fiber_pixel_mean(const Image& img) {
    double mean = 0;
    int count = 0;
    for (const auto& p : img.pixels) {
        if (p[0] == 1 && p[1] == 1 && p[2] == 1) continue;
        mean += (p[0] + p[1] + p[2]) / 3.0;
        ++count;
    }
    return count > 0 ? mean / count : -1;
}

// The supplement's energy test (Fig. 9) in the renderer: a thread BCSDF whose lobe
// energies sum to 1 at sigma_a = 0 renders to the environment, within noise, and is
// never brighter; with lobes summing to 0.8 the ball is visibly darker.
TEST(PathTracer, ThreadBcsdfFurnaceIsNoBrighterThanTheEnvironment) {
    fiber::ThreadParams<Float, 3> t;
    t.scale.lambda = {0.25f, 0.55f, 0.2f};
    Scene s = hair_scene(0.02f, 1500, fiber::ThreadBcsdf<Float, 3>(t));
    s.spp = 128;
    const double full = fiber_pixel_mean(render(s, {.seed = 4, .progress = false}).image);
    EXPECT_NEAR(full, 1, 0.025);
    EXPECT_LT(full, 1.025);
    t.scale.lambda = {0.2f, 0.44f, 0.16f};
    s.materials[0] = FiberMaterial{fiber::ThreadBcsdf<Float, 3>(t)};
    s.spp = 32;
    const double lossy =
        fiber_pixel_mean(render(s, {.seed = 4, .progress = false}).image);
    EXPECT_LT(lossy, 0.9);
    EXPECT_GT(lossy, 0.3);
}

TEST(PathTracer, SameImageAtAnyThreadCount) {
    fiber::ChiangParams<Float, 3> p;
    p.sigma_a = RGB(0.5f, 0.9f, 1.7f);
    Scene s = hair_scene(0.02f, 500, fiber::ChiangBcsdf<Float, 3>(p));
    s.spp = 4;
    set_thread_count(1);
    RenderResult one = render(s, {.seed = 11, .progress = false});
    set_thread_count(2);
    RenderResult two = render(s, {.seed = 11, .progress = false});
    set_thread_count(0);
    ASSERT_EQ(one.image.pixels.size(), two.image.pixels.size());
    for (std::size_t i = 0; i < one.image.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c)
            ASSERT_EQ(one.image.pixels[i][c], two.image.pixels[i][c]) << i;
    RenderResult other = render(s, {.seed = 12, .progress = false});
    EXPECT_NE(other.image.pixels[300][0], one.image.pixels[300][0]);
}

TEST(PathTracer, StopKeepsFinishedTilesOnly) {
    Scene s = sphere_scene(Diffuse{RGB(0.5f)}, 64);
    std::atomic<bool> stop{true};
    RenderResult r = render(s, {.stop = &stop, .progress = false});
    EXPECT_EQ(r.tiles, 16);
    EXPECT_EQ(r.tiles_done, 0);
    EXPECT_EQ(r.samples, 0u);
}

}  // namespace
}  // namespace loom::render
