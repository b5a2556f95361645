// build_scene / load_scene on Mitsuba 3 scenes written here with their data files: a
// scene with every supported plugin builds with the values and transformed geometry
// computed by hand; Mitsuba's defaults; the field-of-view rules; the Loom `patch` shape
// from a loom.patch/1 written by the real writer (tiling, warp/weft bsdfs); Loom's
// two-scale `fabric` bsdf on meshes with UVs, down to a tiny render; and errors that name
// the right file:line.

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <loom/core/error.h>
#include <loom/io/formats/image_file.h>
#include <loom/io/scene/scene_build.h>
#include <loom/io/schemas/fit_json.h>
#include <loom/io/schemas/patch_json.h>
#include <loom/render/fabric_desc.h>
#include <loom/render/path_tracer.h>
#include <loom/yarn/patch.h>
#include <loom/yarn/patch_plies.h>
#include <loom/yarn/weave_draft.h>

#include "support/temp_dir.h"

namespace loom::io {
namespace {

using render::CurveSet;
using render::TriangleMesh;
using test::TempDir;

/// A scene whose \p body starts on line 2.
std::string scene(const std::string& body) {
    return "<scene version=\"3.0.0\">\n" + body + "\n</scene>\n";
}

/// A one-line sensor with Mitsuba's defaults (for scenes about something else).
const std::string k_sensor = "<sensor type=\"perspective\"/>";

render::Scene build(const std::string& body, const TempDir& dir) {
    return build_scene(*parse_scene_string(scene(body), dir.path()));
}

/// The Error that building \p body throws; a test failure if it throws none.
Error build_error(const std::string& body, const TempDir& dir) {
    try {
        build(body, dir);
    } catch (const Error& e) {
        return e;
    }
    ADD_FAILURE() << "no Error thrown for\n" << body;
    return Error("");
}

Eigen::Vector3d vec(const Point3<float>& p) {
    return {p.x, p.y, p.z};
}

Eigen::Vector3d vec(const Normal3<float>& n) {
    return {n.x, n.y, n.z};
}

template <typename T>
const T& material(const render::Scene& s, std::size_t shape) {
    return std::get<T>(s.materials.at(std::size_t(s.shapes.at(shape).material)));
}

template <typename Model>
const Model& fiber_model(const render::Scene& s, std::size_t shape) {
    return std::get<Model>(material<render::FiberMaterial>(s, shape).model);
}

void expect_rgb(const RGB& actual, float r, float g, float b, float tolerance = 1e-6f) {
    EXPECT_NEAR(actual[0], r, tolerance);
    EXPECT_NEAR(actual[1], g, tolerance);
    EXPECT_NEAR(actual[2], b, tolerance);
}

void expect_near(const Eigen::Vector3d& actual, const Eigen::Vector3d& expected,
                 double tolerance = 1e-5) {
    EXPECT_LT((actual - expected).norm(), tolerance)
        << actual.transpose() << " vs " << expected.transpose();
}

template <typename T>
void put(std::string& s, T v) {
    char bytes[sizeof(T)];
    std::memcpy(bytes, &v, sizeof(T));
    s.append(bytes, sizeof(T));
}

/// A .hair file (little-endian) of two strands of 3 points, points array only.
std::string two_strand_hair() {
    std::string s = "HAIR";
    put(s, std::uint32_t(2));  // strands
    put(s, std::uint32_t(6));  // points
    put(s, std::uint32_t(2));  // arrays: points
    put(s, std::uint32_t(2));  // default segments
    put(s, 0.2f);              // default thickness
    put(s, 0.0f);              // default transparency
    for (int c = 0; c < 3; ++c) put(s, 0.0f);
    s.resize(128, '\0');
    for (int i = 0; i < 6; ++i)
        for (float v : {float(i), 0.0f, 0.0f}) put(s, v);
    return s;
}

/// The data files of the full scene, written into \p dir.
void write_full_scene_files(const TempDir& dir) {
    dir.write("tri.obj",
              "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0.25\nvt 1 0.25\nvt 0 1\nf 1/1 2/2 3/3\n");
    dir.write(
        "tri.ply",
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
        "property float y\nproperty float z\nproperty float nx\nproperty float ny\n"
        "property float nz\nelement face 1\nproperty list uchar int vertex_indices\n"
        "end_header\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n");
    dir.write("curve.txt", "0 0 0 0.1\n1 0 0 0.1\n2 0 0 0.1\n3 0 0 0.2\n\n");
    dir.write("strands.hair", two_strand_hair());
    dir.write("cotton.json", thread_to_json(fiber::ThreadParams<double, 3>{},
                                            nlohmann::ordered_json::object())
                                 .dump());
    render::Image sky(4, 2);
    for (auto& p : sky.pixels) p = {1.0f, 2.0f, 3.0f};
    write_image(dir.path() / "sky.exr", sky);
}

const std::string k_full_scene = R"(
<integrator type="path">
    <integer name="max_depth" value="7"/>
    <integer name="rr_depth" value="3"/>
</integrator>
<sensor type="perspective">
    <float name="fov" value="30"/>
    <string name="fov_axis" value="y"/>
    <float name="near_clip" value="0.1"/>
    <transform name="to_world"><lookat origin="0,0,5" target="0,0,0" up="0,1,0"/></transform>
    <film type="hdrfilm">
        <integer name="width" value="64"/><integer name="height" value="32"/>
        <string name="pixel_format" value="rgba"/>
        <string name="component_format" value="float32"/>
        <rfilter type="box"/>
    </film>
    <sampler type="independent">
        <integer name="sample_count" value="16"/><integer name="seed" value="9"/>
    </sampler>
</sensor>
<bsdf type="hair" id="fiber">
    <float name="longitudinal_roughness" value="0.25"/>
    <float name="azimuthal_roughness" value="0.4"/>
    <float name="scale_tilt" value="3"/>
    <float name="int_ior" value="1.6"/>
    <float name="ext_ior" value="1"/>
    <rgb name="sigma_a" value="0.1, 0.2, 0.3"/>
    <float name="scale" value="2"/>
</bsdf>
<shape type="obj">
    <string name="filename" value="tri.obj"/>
    <transform name="to_world"><translate x="1" y="2" z="3"/></transform>
    <bsdf type="diffuse"><rgb name="reflectance" value="0.2, 0.3, 0.4"/></bsdf>
</shape>
<shape type="ply">
    <string name="filename" value="tri.ply"/>
    <boolean name="flip_normals" value="true"/>
    <bsdf type="dielectric"><string name="int_ior" value="Water"/>
        <float name="ext_ior" value="1"/></bsdf>
</shape>
<shape type="rectangle">
    <transform name="to_world"><scale value="2"/><translate z="1"/></transform>
    <bsdf type="conductor"><rgb name="eta" value="0.2, 0.9, 1.1"/>
        <rgb name="k" value="3.9, 2.4, 2.1"/></bsdf>
    <emitter type="area"><rgb name="radiance" value="5, 6, 7"/></emitter>
</shape>
<shape type="cylinder">
    <point name="p0" value="0, 0, 0"/><point name="p1" value="0, 0, 2"/>
    <float name="radius" value="0.5"/>
    <transform name="to_world"><translate x="1"/></transform>
    <bsdf type="twosided"><bsdf type="roughconductor">
        <string name="distribution" value="ggx"/><float name="alpha" value="0.2"/>
    </bsdf></bsdf>
</shape>
<shape type="sphere">
    <point name="center" value="0, 1, 0"/><float name="radius" value="2"/>
    <transform name="to_world"><scale value="3"/></transform>
</shape>
<shape type="bsplinecurve">
    <string name="filename" value="curve.txt"/>
    <transform name="to_world"><scale value="2"/></transform>
    <ref id="fiber"/>
</shape>
<shape type="linearcurve">
    <string name="filename" value="curve.txt"/>
    <bsdf type="hair"/>
</shape>
<shape type="hair">
    <string name="filename" value="strands.hair"/>
    <float name="radius" value="0.05"/>
    <ref id="fiber"/>
</shape>
<shape type="bsplinecurve">
    <string name="filename" value="curve.txt"/>
    <bsdf type="thread"><string name="filename" value="cotton.json"/>
        <rgb name="sigma_a" value="0.5, 0.6, 0.7"/><float name="alpha_scale" value="2"/></bsdf>
</shape>
<emitter type="constant"><rgb name="radiance" value="0.5"/></emitter>
<emitter type="envmap">
    <string name="filename" value="sky.exr"/><float name="scale" value="2"/>
    <transform name="to_world"><rotate y="1" angle="90"/></transform>
</emitter>
<emitter type="point">
    <point name="position" value="1, 2, 3"/><rgb name="intensity" value="10"/>
</emitter>
<emitter type="directional">
    <vector name="direction" value="0, -2, 0"/><rgb name="irradiance" value="3"/>
</emitter>
)";

TEST(SceneBuild, FullSceneIntegratorSensorFilmSampler) {
    TempDir dir("scene_build_full");
    write_full_scene_files(dir);
    const render::Scene s = build(k_full_scene, dir);
    EXPECT_EQ(s.max_depth, 7);
    EXPECT_EQ(s.rr_depth, 3);
    EXPECT_EQ(s.spp, 16);
    EXPECT_EQ(s.seed, 9u);
    EXPECT_EQ(s.camera.width, 64);
    EXPECT_EQ(s.camera.height, 32);
    EXPECT_EQ(s.camera.filter, render::PixelFilter::Box);
    EXPECT_DOUBLE_EQ(s.camera.fov_deg, 30);
    EXPECT_FALSE(s.camera.fov_along_x);
    // lookat: columns [left, up, direction, origin] = [-x, +y, -z, (0, 0, 5)].
    Eigen::Matrix4d expected;
    expected << -1, 0, 0, 0, 0, 1, 0, 0, 0, 0, -1, 5, 0, 0, 0, 1;
    EXPECT_LT((s.camera.to_world - expected).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(SceneBuild, FullSceneMeshesAreInWorldSpace) {
    TempDir dir("scene_build_meshes");
    write_full_scene_files(dir);
    const render::Scene s = build(k_full_scene, dir);
    ASSERT_EQ(s.shapes.size(), 9u);

    // obj: translated, v flipped (Mitsuba's flip_tex_coords), smooth normals computed.
    const auto& obj = std::get<TriangleMesh>(s.shapes[0].geometry);
    ASSERT_EQ(obj.positions.size(), 3u);
    expect_near(vec(obj.positions[0]), {1, 2, 3});
    expect_near(vec(obj.positions[1]), {2, 2, 3});
    expect_near(vec(obj.positions[2]), {1, 3, 3});
    EXPECT_FLOAT_EQ(obj.uvs[0].y, 0.75f);
    EXPECT_FLOAT_EQ(obj.uvs[2].y, 0.0f);
    ASSERT_EQ(obj.normals.size(), 3u);
    expect_near(vec(obj.normals[1]), {0, 0, 1});
    expect_rgb(material<render::Diffuse>(s, 0).reflectance, 0.2f, 0.3f, 0.4f);

    // ply with flip_normals: winding reversed, normals negated.
    const auto& ply = std::get<TriangleMesh>(s.shapes[1].geometry);
    EXPECT_EQ(ply.triangles[0], (std::array<std::uint32_t, 3>{0, 2, 1}));
    expect_near(vec(ply.normals[0]), {0, 0, -1});
    EXPECT_FLOAT_EQ(material<render::Dielectric>(s, 1).eta, 1.333f);

    // rectangle: [-1, 1]^2 scaled by 2 then lifted to z = 1; uv corners; an emitter.
    const auto& rect = std::get<TriangleMesh>(s.shapes[2].geometry);
    ASSERT_EQ(rect.positions.size(), 4u);
    expect_near(vec(rect.positions[0]), {-2, -2, 1});
    expect_near(vec(rect.positions[1]), {2, -2, 1});
    expect_near(vec(rect.positions[2]), {2, 2, 1});
    expect_near(vec(rect.positions[3]), {-2, 2, 1});
    EXPECT_EQ(rect.uvs[2], (Point2<float>{1, 1}));
    const Eigen::Vector3d rect_ng =
        (vec(rect.positions[1]) - vec(rect.positions[0]))
            .cross(vec(rect.positions[2]) - vec(rect.positions[0]));
    EXPECT_GT(rect_ng.z(), 0);  // counter-clockwise seen from +z: the front
    expect_rgb(s.shapes[2].emitted, 5, 6, 7);
    EXPECT_FALSE(s.shapes[0].is_emitter());
    const auto& metal = material<render::Conductor>(s, 2);
    expect_rgb(metal.eta, 0.2f, 0.9f, 1.1f);
    expect_rgb(metal.k, 3.9f, 2.4f, 2.1f);
    EXPECT_EQ(metal.alpha, 0.0f);

    // sphere: center and radius scaled by 3.
    const auto& sphere = std::get<render::Sphere>(s.shapes[4].geometry);
    expect_near(vec(sphere.center), {0, 3, 0});
    EXPECT_FLOAT_EQ(sphere.radius, 6.0f);
    expect_rgb(material<render::Diffuse>(s, 4).reflectance, 0.5f, 0.5f, 0.5f);
}

TEST(SceneBuild, CylinderIsAnOutwardTubeAroundItsAxis) {
    TempDir dir("scene_build_cylinder");
    write_full_scene_files(dir);
    const render::Scene s = build(k_full_scene, dir);
    const auto& tube = std::get<TriangleMesh>(s.shapes.at(3).geometry);
    ASSERT_EQ(tube.positions.size(), tube.normals.size());
    ASSERT_EQ(tube.positions.size(), tube.uvs.size());
    EXPECT_EQ(tube.triangles.size(), 2u * 256 * 4);
    double z_min = 1e9, z_max = -1e9;
    for (std::size_t i = 0; i < tube.positions.size(); ++i) {
        const Eigen::Vector3d p = vec(tube.positions[i]), n = vec(tube.normals[i]);
        const Eigen::Vector3d radial(p.x() - 1, p.y(), 0);  // axis: x = 1, y = 0
        EXPECT_NEAR(radial.norm(), 0.5, 1e-5);
        EXPECT_NEAR(n.norm(), 1, 1e-5);
        EXPECT_GT(n.dot(radial), 0.49);  // outward and radial
        EXPECT_NEAR(tube.uvs[i].y, p.z() / 2, 1e-6);
        EXPECT_GE(tube.uvs[i].x, 0);
        EXPECT_LE(tube.uvs[i].x, 1);
        z_min = std::min(z_min, p.z());
        z_max = std::max(z_max, p.z());
    }
    EXPECT_NEAR(z_min, 0, 1e-6);
    EXPECT_NEAR(z_max, 2, 1e-6);
    for (const auto& t : tube.triangles) {  // winding agrees with the normals
        const Eigen::Vector3d a = vec(tube.positions[t[0]]);
        const Eigen::Vector3d ng =
            (vec(tube.positions[t[1]]) - a).cross(vec(tube.positions[t[2]]) - a);
        ASSERT_GT(ng.dot(vec(tube.normals[t[0]])), 0);
    }
    const auto& metal = material<render::Conductor>(s, 3);  // through twosided
    EXPECT_FLOAT_EQ(metal.alpha, 0.2f);
    expect_rgb(metal.eta, 0, 0, 0);
    expect_rgb(metal.k, 1, 1, 1);
}

TEST(SceneBuild, FullSceneCurvesAndFiberMaterials) {
    TempDir dir("scene_build_curves");
    write_full_scene_files(dir);
    const render::Scene s = build(k_full_scene, dir);

    // bsplinecurve scaled by 2: positions and radii doubled.
    const auto& spline = std::get<CurveSet>(s.shapes.at(5).geometry);
    EXPECT_EQ(spline.basis, render::CurveBasis::Bspline);
    ASSERT_EQ(spline.points.size(), 4u);
    expect_near(vec(spline.points[3]), {6, 0, 0});
    EXPECT_FLOAT_EQ(spline.radii[0], 0.2f);
    EXPECT_FLOAT_EQ(spline.radii[3], 0.4f);
    const auto& chiang = fiber_model<fiber::ChiangBcsdf<Float, 3>>(s, 5).params();
    EXPECT_FLOAT_EQ(chiang.beta_m, 0.25f);
    EXPECT_FLOAT_EQ(chiang.beta_n, 0.4f);
    EXPECT_FLOAT_EQ(chiang.alpha, 3.0f);
    EXPECT_FLOAT_EQ(chiang.eta, 1.6f);
    expect_rgb(chiang.sigma_a, 0.2f, 0.4f, 0.6f);  // times scale 2

    // linearcurve with Mitsuba's hair defaults: amber in air, 1.3 / 0.2 melanin.
    const auto& linear = std::get<CurveSet>(s.shapes.at(6).geometry);
    EXPECT_EQ(linear.basis, render::CurveBasis::Linear);
    EXPECT_FLOAT_EQ(linear.radii[3], 0.2f);
    const auto& brown = fiber_model<fiber::ChiangBcsdf<Float, 3>>(s, 6).params();
    EXPECT_NEAR(brown.eta, 1.55 / 1.000277, 1e-6);
    EXPECT_FLOAT_EQ(brown.beta_m, 0.3f);
    EXPECT_FLOAT_EQ(brown.alpha, 2.0f);
    expect_rgb(brown.sigma_a, 1.3f * 0.419f + 0.2f * 0.187f, 1.3f * 0.697f + 0.2f * 0.4f,
               1.3f * 1.37f + 0.2f * 1.05f, 1e-5f);

    // hair: two strands of three points with the given radius; the shared bsdf.
    const auto& hair = std::get<CurveSet>(s.shapes.at(7).geometry);
    EXPECT_EQ(hair.basis, render::CurveBasis::Linear);
    EXPECT_EQ(hair.strand_count(), 2u);
    EXPECT_EQ(hair.strand_end(0), 3u);
    EXPECT_FLOAT_EQ(hair.radii[5], 0.05f);
    EXPECT_EQ(s.shapes[7].material, s.shapes[5].material);  // <ref> shares it

    // thread with sigma_a replaced and its longitudinal roughness doubled.
    const auto& thread = fiber_model<fiber::ThreadBcsdf<Float, 3>>(s, 8).params();
    expect_rgb(thread.sigma_a, 0.5f, 0.6f, 0.7f);
    for (int p = 0; p < 3; ++p)
        EXPECT_FLOAT_EQ(thread.beta_m[p], 0.6f);  // 0.3 x alpha_scale
    EXPECT_FLOAT_EQ(thread.eta, 1.55f);
}

TEST(SceneBuild, FullSceneLights) {
    TempDir dir("scene_build_lights");
    write_full_scene_files(dir);
    const render::Scene s = build(k_full_scene, dir);
    ASSERT_EQ(s.lights.size(), 4u);
    expect_rgb(std::get<render::ConstantLight>(s.lights[0]).radiance, 0.5f, 0.5f, 0.5f);
    const auto& env = std::get<render::EnvMapLight>(s.lights[1]);
    expect_rgb(env.radiance(Vec3f(0, 1, 0)), 2, 4, 6, 1e-5f);  // pixels times scale 2
    const auto& point = std::get<render::PointLight>(s.lights[2]);
    expect_near(vec(point.position), {1, 2, 3});
    expect_rgb(point.intensity, 10, 10, 10);
    const auto& sun = std::get<render::DirectionalLight>(s.lights[3]);
    expect_near({sun.direction.x, sun.direction.y, sun.direction.z}, {0, -1, 0});
    expect_rgb(sun.irradiance, 3, 3, 3);
}

TEST(SceneBuild, HairReflectanceUsesChiangsColourMapping) {
    TempDir dir("scene_build_hair_colour");
    dir.write("curve.txt", "0 0 0 0.1\n1 0 0 0.1\n");
    const render::Scene s = build(k_sensor + R"(<shape type="linearcurve">
        <string name="filename" value="curve.txt"/>
        <bsdf type="hair"><rgb name="reflectance" value="0.8, 0.5, 0.2"/>
            <float name="azimuthal_roughness" value="0.5"/></bsdf></shape>)",
                                  dir);
    const RGB expected = fiber::sigma_a_from_color(RGB(0.8f, 0.5f, 0.2f), Float(0.5));
    const auto& p = fiber_model<fiber::ChiangBcsdf<Float, 3>>(s, 0).params();
    expect_rgb(p.sigma_a, expected[0], expected[1], expected[2]);
    EXPECT_GT(p.sigma_a[2], p.sigma_a[0]);  // a reddish fiber absorbs blue most
}

TEST(SceneBuild, MitsubaDefaults) {
    TempDir dir("scene_build_defaults");
    const render::Scene s = build(k_sensor + "<shape type=\"rectangle\"/>", dir);
    EXPECT_EQ(s.camera.width, 768);
    EXPECT_EQ(s.camera.height, 576);
    EXPECT_EQ(s.camera.filter, render::PixelFilter::Gaussian);
    EXPECT_EQ(s.spp, 4);
    EXPECT_EQ(s.seed, 0u);
    EXPECT_EQ(s.max_depth, -1);
    EXPECT_EQ(s.rr_depth, 5);
    EXPECT_TRUE(s.camera.to_world.isIdentity());
    ASSERT_EQ(s.materials.size(), 1u);
    expect_rgb(material<render::Diffuse>(s, 0).reflectance, 0.5f, 0.5f, 0.5f);
    EXPECT_TRUE(s.lights.empty());
}

TEST(SceneBuild, FieldOfViewRules) {
    TempDir dir("scene_build_fov");
    auto camera = [&](const std::string& props, int width, int height) {
        return build(fmt::format("<sensor type=\"perspective\">{}<film type=\"hdrfilm\">"
                                 "<integer name=\"width\" value=\"{}\"/><integer "
                                 "name=\"height\" value=\"{}\"/></film></sensor>",
                                 props, width, height),
                     dir)
            .camera;
    };
    // No fov: focal length 50mm on 36 x 24 mm film; at aspect 1.5 the horizontal field
    // of view is 2 atan(18 / 50).
    const double x50 = 2 * std::atan(18.0 / 50) * 180 / Pi;
    render::CameraDesc c = camera("", 48, 32);
    EXPECT_NEAR(c.fov_deg, x50, 1e-9);
    EXPECT_TRUE(c.fov_along_x);
    c = camera("<string name=\"focal_length\" value=\"25mm\"/>", 48, 32);
    EXPECT_NEAR(c.fov_deg, 2 * std::atan(18.0 / 25) * 180 / Pi, 1e-9);
    // smaller / larger pick the axis by the aspect ratio.
    c = camera(
        "<float name=\"fov\" value=\"40\"/><string name=\"fov_axis\" "
        "value=\"smaller\"/>",
        64, 32);
    EXPECT_FALSE(c.fov_along_x);
    EXPECT_DOUBLE_EQ(c.fov_deg, 40);
    c = camera(
        "<float name=\"fov\" value=\"40\"/><string name=\"fov_axis\" "
        "value=\"larger\"/>",
        64, 32);
    EXPECT_TRUE(c.fov_along_x);
    // A diagonal fov is converted to the horizontal one.
    const double diagonal = 2 * std::atan(std::hypot(18.0, 12.0) / 50) * 180 / Pi;
    c = camera(fmt::format("<float name=\"fov\" value=\"{}\"/><string name=\"fov_axis\" "
                           "value=\"diagonal\"/>",
                           diagonal),
               48, 32);
    EXPECT_NEAR(c.fov_deg, x50, 1e-9);
}

/// A plain-weave patch (2 x 2 yarns, 2 plies each) written by the real writer.
void write_patch(const TempDir& dir) {
    const yarn::Patch patch = yarn::initial_patch(yarn::builtin_draft("plain"), {});
    const std::vector<yarn::PliedYarn> plies = yarn::ply_patch(patch, {});
    dir.write("plain.json",
              patch_to_json(patch, plies, {}, nlohmann::ordered_json::object()).dump());
}

const std::string k_thread_bsdf =
    "<bsdf type=\"thread\"><string name=\"filename\" "
    "value=\"cotton.json\"/></bsdf>";

TEST(SceneBuild, PatchTilesShiftByTheLattice) {
    TempDir dir("scene_build_patch");
    write_full_scene_files(dir);
    write_patch(dir);
    auto curves = [&](const std::string& tiles) {
        const render::Scene s = build(k_sensor + "<shape type=\"patch\"><string "
                                                 "name=\"filename\" value=\"plain.json\"/>"
                                          + tiles + k_thread_bsdf + "</shape>",
                                      dir);
        EXPECT_EQ(s.shapes.size(), 1u);  // one bsdf for warp and weft: one shape
        return std::get<CurveSet>(s.shapes.at(0).geometry);
    };
    const CurveSet one = curves("");
    const CurveSet two = curves("<integer name=\"tiles_x\" value=\"2\"/>");
    ASSERT_EQ(one.strand_count(), 8u);  // 4 yarns x 2 plies
    ASSERT_EQ(two.strand_count(), 16u);
    ASSERT_EQ(two.points.size(), 2 * one.points.size());
    EXPECT_EQ(one.basis, render::CurveBasis::Bspline);

    const nlohmann::json doc =
        nlohmann::json::parse(std::ifstream(dir.path() / "plain.json"));
    const auto a = doc["lattice"]["a"].get<std::array<double, 3>>();
    const Eigen::Vector3d lattice_a(a[0], a[1], a[2]);
    EXPECT_GT(lattice_a.norm(), 0);
    // Both sets hold warp strands, then weft strands; the second tile's copy of each
    // strand is the first tile's one shifted by a.
    const auto& yarn0 = doc["yarns"][0];
    const auto c0 = yarn0["plies"][0]["control_points"][0].get<std::array<double, 3>>();
    expect_near(vec(one.points[0]), {c0[0], c0[1], c0[2]});
    EXPECT_FLOAT_EQ(one.radii[0], float(yarn0["plies"][0]["radius"].get<double>()));
    const std::size_t warp_strands = 4, warp_points = one.strand_begin[warp_strands];
    for (std::size_t i = 0; i < warp_points; ++i)
        expect_near(vec(two.points[warp_points + i]), vec(two.points[i]) + lattice_a);
}

TEST(SceneBuild, ZeroVertexNormalsAreReplacedByTheFacesNormal) {
    // `vn 0 0 0` (and a PLY's nx ny nz of 0) shade with the faces' normal, as in pbrt
    // and Mitsuba; it never reaches the renderer as a zero (NaN once normalised).
    TempDir dir("scene_build_zero_normals");
    dir.write("zero.obj",
              "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvn 0 0 0\nvn 0 0 -1\n"
              "f 1//1 2//1 3//2\nf 2//1 4//1 3//2\n");
    dir.write("zero.ply",
              "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float "
              "y\nproperty float z\nproperty float nx\nproperty float ny\nproperty float "
              "nz\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
              "0 0 0 0 0 0\n1 0 0 0 0 0\n0 1 0 0 0 1\n3 0 1 2\n");
    for (const char* file : {"obj\"><string name=\"filename\" value=\"zero.obj",
                             "ply\"><string name=\"filename\" value=\"zero.ply"}) {
        const render::Scene s =
            build(k_sensor + "<shape type=\"" + file
                      + "\"/><transform name=\"to_world\"><scale value=\"2\"/>"
                        "</transform></shape>",
                  dir);
        const auto& mesh = std::get<TriangleMesh>(s.shapes.at(0).geometry);
        ASSERT_EQ(mesh.normals.size(), mesh.positions.size()) << file;
        for (const Normal3<float>& n : mesh.normals) {
            // The faces face +z; the one given normal (0, 0, -1 or +1) stays as it is.
            EXPECT_FLOAT_EQ(vec(n).norm(), 1) << file;
            EXPECT_FLOAT_EQ(std::abs(n.z), 1) << file;
        }
    }
}

TEST(SceneBuild, WorldCoordinatesBeyondTheBoundAreErrorsAtTheShape) {
    // Each number is within +-1e15, their product is not: the built geometry is checked
    // before the renderer (and Embree) sees it.
    TempDir dir("scene_build_world_bound");
    const Error rectangle = build_error(
        k_sensor
            + "<shape type=\"rectangle\">\n<transform name=\"to_world\"><scale "
              "value=\"-1e10\"/><scale value=\"1e10\"/></transform></shape>",
        dir);
    EXPECT_EQ(rectangle.message(),
              "a vertex at (1e+20, 1e+20, 0) is beyond +-1e+15, the largest world "
              "coordinate Loom renders");
    EXPECT_EQ(rectangle.where(), "<string>:3");
    const Error sphere = build_error(
        k_sensor
            + "<shape type=\"sphere\">\n<float name=\"radius\" value=\"1e10\"/>"
              "<transform name=\"to_world\"><scale value=\"1e10\"/></transform></shape>",
        dir);
    EXPECT_EQ(sphere.message(),
              "a radius of 1e+20 is not in [0, 1e+15], the radii Loom renders");
    const Error camera = build_error(
        "<sensor type=\"perspective\">\n<transform name=\"to_world\"><translate "
        "x=\"1e15\"/><translate x=\"1e15\"/></transform></sensor>",
        dir);
    EXPECT_EQ(camera.message(),
              "the camera's origin (2e+15, 0, 0) is beyond +-1e+15, the largest world "
              "coordinate Loom renders");
    EXPECT_EQ(camera.where(), "<string>:3");
}

TEST(SceneBuild, PatchCoordinatesBeyondTheBoundAreErrors) {
    TempDir dir("scene_build_patch_bound");
    write_full_scene_files(dir);
    write_patch(dir);
    nlohmann::json doc = nlohmann::json::parse(std::ifstream(dir.path() / "plain.json"));
    doc["yarns"][0]["plies"][0]["control_points"][1][0] = 3.4e38;
    dir.write("huge.json", doc.dump());
    const Error e = build_error(k_sensor
                                    + "<shape type=\"patch\"><string name=\"filename\" "
                                      "value=\"huge.json\"/>"
                                    + k_thread_bsdf + "</shape>",
                                dir);
    EXPECT_EQ(e.message(),
              "control_points[1] 3.4e+38 is out of range: expected a number in [-1e+15, "
              "1e+15]");
    EXPECT_EQ(e.where(), (dir.path() / "huge.json").string() + ": yarns[0].plies[0]");
}

TEST(SceneBuild, PatchWarpAndWeftBsdfsGiveTwoShapes) {
    TempDir dir("scene_build_patch_roles");
    write_full_scene_files(dir);
    write_patch(dir);
    const render::Scene s = build(
        k_sensor + R"(<shape type="patch"><string name="filename" value="plain.json"/>
            <transform name="to_world"><scale value="0.5"/></transform>
            <bsdf type="hair" name="warp"><rgb name="sigma_a" value="1, 1, 1"/></bsdf>
            <bsdf type="hair" name="weft"><rgb name="sigma_a" value="2, 2, 2"/></bsdf>
        </shape>)",
        dir);
    ASSERT_EQ(s.shapes.size(), 2u);
    const auto& warp = std::get<CurveSet>(s.shapes[0].geometry);
    const auto& weft = std::get<CurveSet>(s.shapes[1].geometry);
    EXPECT_EQ(warp.strand_count(), 4u);
    EXPECT_EQ(weft.strand_count(), 4u);
    expect_rgb(fiber_model<fiber::ChiangBcsdf<Float, 3>>(s, 0).params().sigma_a, 1, 1, 1);
    expect_rgb(fiber_model<fiber::ChiangBcsdf<Float, 3>>(s, 1).params().sigma_a, 2, 2, 2);
    // to_world scales the radii with the positions.
    const nlohmann::json doc =
        nlohmann::json::parse(std::ifstream(dir.path() / "plain.json"));
    EXPECT_FLOAT_EQ(weft.radii[0],
                    float(0.5 * doc["yarns"][2]["plies"][0]["radius"].get<double>()));
}

TEST(SceneBuild, LoadSceneReadsTheFileWithDefines) {
    TempDir dir("scene_build_load");
    dir.write("curve.txt", "0 0 0 0.1\n1 0 0 0.1\n2 0 0 0.1\n3 0 0 0.2\n\n");
    const auto path = dir.write(
        "scene.xml", scene("<default name=\"spp\" value=\"2\"/>\n"
                           "<sensor type=\"perspective\"><sampler type=\"independent\">"
                           "<integer name=\"sample_count\" value=\"$spp\"/></sampler>"
                           "</sensor>\n<shape type=\"linearcurve\"><string "
                           "name=\"filename\" value=\"curve.txt\"/><bsdf type=\"hair\"/>"
                           "</shape>"));
    EXPECT_EQ(load_scene(path, {{"spp", "8"}}).spp, 8);
    EXPECT_EQ(load_scene(path).spp, 2);
    dir.write("curve.txt", "");
    try {
        load_scene(path);
        ADD_FAILURE() << "no Error for an empty curve file";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.where()).find("curve.txt"), std::string::npos)
            << e.what();
    }
}

/// Expects building \p body to fail at line \p line with a message containing \p text.
void expect_error(const std::string& body, int line, const std::string& text,
                  const TempDir& dir) {
    const Error e = build_error(body, dir);
    EXPECT_EQ(e.where(), fmt::format("<string>:{}", line)) << e.what();
    EXPECT_NE(e.message().find(text), std::string::npos) << e.what();
}

TEST(SceneBuild, ErrorsNameTheLine) {
    TempDir dir("scene_build_errors");
    write_full_scene_files(dir);
    const std::string sensor = k_sensor + "\n";  // line 2; the rest from line 3
    expect_error(sensor + "<shape type=\"foo\"/>", 3, "unsupported shape type 'foo'",
                 dir);
    expect_error(sensor + "<shape type=\"rectangle\">\n<bsdf type=\"plastic\"/></shape>",
                 4, "unsupported bsdf type 'plastic'", dir);
    expect_error(sensor + "<shape type=\"rectangle\"><bsdf type=\"diffuse\">\n"
                          "<float name=\"foo\" value=\"1\"/></bsdf></shape>",
                 4, "unsupported property 'foo' of bsdf 'diffuse'", dir);
    expect_error(sensor + "<shape type=\"rectangle\"><bsdf type=\"roughconductor\">\n"
                          "<string name=\"distribution\" value=\"beckmann\"/>"
                          "</bsdf></shape>",
                 4, "distribution 'beckmann'", dir);
    expect_error(sensor + "<shape type=\"rectangle\">\n<bsdf type=\"roughconductor\"/>"
                          "</shape>",
                 4, "Mitsuba's default is 'beckmann'", dir);
    expect_error(sensor + "<emitter type=\"area\"/>", 3, "must be nested in a shape",
                 dir);
    expect_error(sensor + "<shape type=\"linearcurve\"><string name=\"filename\" "
                          "value=\"curve.txt\"/>\n<bsdf type=\"hair\"><float "
                          "name=\"longitudinal_roughness\" value=\"1.5\"/></bsdf></shape>",
                 4, "beta_m = 1.5 is outside", dir);
    expect_error(sensor + "<shape type=\"obj\">\n<string name=\"filename\" "
                          "value=\"missing.obj\"/></shape>",
                 4, "missing.obj", dir);
}

TEST(SceneBuild, ErrorsForWhatLoomCannotRender) {
    TempDir dir("scene_build_limits");
    write_full_scene_files(dir);
    const std::string sensor = k_sensor + "\n";
    expect_error("<shape type=\"rectangle\"/>", 1, "no sensor", dir);
    expect_error(sensor + "<shape type=\"linearcurve\">\n<string name=\"filename\" "
                          "value=\"curve.txt\"/></shape>",
                 3, "curve shapes need a fiber bsdf", dir);
    expect_error(sensor + "<shape type=\"rectangle\">\n<bsdf type=\"hair\"/></shape>", 3,
                 "is a surface", dir);
    expect_error(sensor + "<shape type=\"sphere\">\n<emitter type=\"area\"/></shape>", 4,
                 "need a triangle mesh", dir);
    expect_error(sensor + "<shape type=\"sphere\"><transform name=\"to_world\">\n"
                          "<scale x=\"1\" y=\"2\" z=\"1\"/></transform></shape>",
                 3, "uniformly", dir);
    expect_error(sensor + "<shape type=\"rectangle\"><bsdf type=\"dielectric\">\n"
                          "<string name=\"int_ior\" value=\"unobtainium\"/>"
                          "</bsdf></shape>",
                 4, "unknown int_ior 'unobtainium'", dir);
    expect_error(sensor + "<shape type=\"rectangle\"><bsdf type=\"conductor\">\n"
                          "<string name=\"material\" value=\"Au\"/></bsdf></shape>",
                 4, "named conductor material 'Au'", dir);
    expect_error(sensor + "<sensor type=\"perspective\"/>", 3, "more than one sensor",
                 dir);
    expect_error(
        "<sensor type=\"perspective\">\n<float name=\"fov\" value=\"30\"/>"
        "<string name=\"fov_axis\" value=\"z\"/></sensor>",
        3, "fov_axis 'z'", dir);
    expect_error(sensor + "<shape type=\"linearcurve\"><string name=\"filename\" "
                          "value=\"curve.txt\"/>\n<bsdf type=\"hair\"><float "
                          "name=\"eumelanin\" value=\"1\"/><rgb name=\"sigma_a\" "
                          "value=\"1\"/></bsdf></shape>",
                 4, "give the absorption one way", dir);
    expect_error(sensor + "<integrator type=\"volpath\"/>", 3,
                 "unsupported integrator type 'volpath'", dir);
}

/// The plain-weave patch of write_patch as the renderer makes a fabric of it.
render::FabricDesc plain_fabric(float height_scale) {
    const yarn::Patch patch = yarn::initial_patch(yarn::builtin_draft("plain"), {});
    return render::fabric_from_patch(patch, yarn::ply_patch(patch, {}), height_scale);
}

/// Expects \p actual to hold the strands of \p expected.
void expect_same_curves(const CurveSet& actual, const CurveSet& expected) {
    EXPECT_EQ(actual.basis, render::CurveBasis::Bspline);
    ASSERT_EQ(actual.strand_begin, expected.strand_begin);
    ASSERT_EQ(actual.points.size(), expected.points.size());
    for (std::size_t i = 0; i < actual.points.size(); ++i) {
        expect_near(vec(actual.points[i]), vec(expected.points[i]), 1e-6);
        EXPECT_FLOAT_EQ(actual.radii[i], expected.radii[i]);
    }
}

/// The lowest and the highest control point z of \p set.
std::pair<float, float> z_range(const CurveSet& set) {
    const auto [lo, hi] = std::minmax_element(
        set.points.begin(), set.points.end(),
        [](const Point3<float>& a, const Point3<float>& b) { return a.z < b.z; });
    return {lo->z, hi->z};
}

/// The fiber model of material \p index of \p s, null if it is another one.
template <typename Model>
const Model* fiber_model_at(const render::Scene& s, int index) {
    return std::get_if<Model>(
        &std::get<render::FiberMaterial>(s.materials.at(std::size_t(index))).model);
}

using Chiang = fiber::ChiangBcsdf<Float, 3>;
using Thread = fiber::ThreadBcsdf<Float, 3>;

/// A rectangle with thread warp and hair weft, and a cylinder with one hair bsdf for
/// both and the yarns' height doubled.
const std::string k_fabric_shapes = R"(
<shape type="rectangle">
    <bsdf type="fabric">
        <string name="filename" value="plain.json"/>
        <float name="patch_u" value="0.05"/><float name="patch_v" value="0.1"/>
        <bsdf type="thread" name="warp"><string name="filename" value="cotton.json"/></bsdf>
        <bsdf type="hair" name="weft"/>
    </bsdf>
</shape>
<shape type="cylinder">
    <float name="radius" value="0.5"/>
    <bsdf type="fabric">
        <string name="filename" value="plain.json"/>
        <float name="patch_u" value="0.25"/><float name="patch_v" value="0.5"/>
        <float name="height_scale" value="2"/>
        <bsdf type="hair"><float name="longitudinal_roughness" value="0.2"/></bsdf>
    </bsdf>
</shape>)";

// Without patch_u and patch_v a patch lies on its mesh at its own size in mm: on a
// rectangle scaled by 10 (UVs [0, 1] over 20 mm) one patch spans a_x / 20 of u; on a
// cylinder of radius 0.5 and length 3, a_x over the circumference (of the 64-sided tube:
// 0.04 % short of pi) and b_y / 3 of v. A bsdf shared by both is sized on each.
TEST(SceneBuild, FabricWithoutAUvSizeLiesAtItsOwnSize) {
    TempDir dir("scene_build_fabric_size");
    write_full_scene_files(dir);
    write_patch(dir);
    const std::string scene = k_sensor + R"(
<bsdf type="fabric" id="cloth">
    <string name="filename" value="plain.json"/>
    <bsdf type="hair"/>
</bsdf>
<shape type="rectangle">
    <transform name="to_world"><scale value="10"/></transform>
    <ref id="cloth"/>
</shape>
<shape type="cylinder">
    <point name="p1" value="0, 0, 3"/>
    <float name="radius" value="0.5"/>
    <ref id="cloth"/>
</shape>
<shape type="rectangle">
    <transform name="to_world"><scale value="10"/><translate value="0, 0, 5"/></transform>
    <ref id="cloth"/>
</shape>)";
    const render::Scene s = build(scene, dir);
    ASSERT_EQ(s.fabrics.size(), 2u);  // the two rectangles share one
    EXPECT_EQ(s.shapes[0].fabric, 0);
    EXPECT_EQ(s.shapes[1].fabric, 1);
    EXPECT_EQ(s.shapes[2].fabric, 0);
    const render::FabricDesc &rect = s.fabrics[0], &tube = s.fabrics[1];
    EXPECT_NEAR(rect.patch_u, rect.ax / 20, 1e-6 * rect.ax);
    EXPECT_NEAR(rect.patch_v, rect.by / 20, 1e-6 * rect.by);
    EXPECT_NEAR(tube.patch_u, tube.ax / Pi, 1e-3 * tube.ax / Pi);
    EXPECT_NEAR(tube.patch_v, tube.by / 3, 1e-6 * tube.by);
}

TEST(SceneBuild, FabricOnARectangleAndACylinder) {
    TempDir dir("scene_build_fabric");
    write_full_scene_files(dir);
    write_patch(dir);
    const render::Scene s = build(k_sensor + k_fabric_shapes, dir);
    ASSERT_EQ(s.shapes.size(), 2u);
    ASSERT_EQ(s.fabrics.size(), 2u);
    const nlohmann::json doc =
        nlohmann::json::parse(std::ifstream(dir.path() / "plain.json"));
    for (std::size_t i = 0; i < 2; ++i) {
        EXPECT_EQ(s.shapes[i].fabric, int(i));
        const auto& mesh = std::get<TriangleMesh>(s.shapes[i].geometry);
        EXPECT_EQ(mesh.uvs.size(), mesh.positions.size());
        const render::FabricDesc& f = s.fabrics[i];
        EXPECT_FLOAT_EQ(f.ax, float(doc["lattice"]["a"][0].get<double>()));
        EXPECT_FLOAT_EQ(f.by, float(doc["lattice"]["b"][1].get<double>()));
        EXPECT_EQ(f.warp.strand_count(), 4u);  // 2 yarns x 2 plies
        EXPECT_EQ(f.weft.strand_count(), 4u);
        EXPECT_EQ(s.shapes[i].material, f.warp_material);
    }
    const render::FabricDesc &rect = s.fabrics[0], &tube = s.fabrics[1];
    EXPECT_FLOAT_EQ(rect.patch_u, 0.05f);
    EXPECT_FLOAT_EQ(rect.patch_v, 0.1f);
    EXPECT_FLOAT_EQ(tube.patch_u, 0.25f);
    EXPECT_FLOAT_EQ(tube.patch_v, 0.5f);

    // The yarns are the renderer's own fabric of the patch, z scaled by height_scale.
    expect_same_curves(rect.warp, plain_fabric(1).warp);
    expect_same_curves(rect.weft, plain_fabric(1).weft);
    expect_same_curves(tube.warp, plain_fabric(2).warp);
    expect_same_curves(tube.weft, plain_fabric(2).weft);
    for (const auto& [flat, tall] :
         {std::pair(&rect.warp, &tube.warp), std::pair(&rect.weft, &tube.weft)}) {
        const auto [lo, hi] = z_range(*flat);
        EXPECT_GT(hi - lo, 0);
        EXPECT_FLOAT_EQ(z_range(*tall).first, 2 * lo);
        EXPECT_FLOAT_EQ(z_range(*tall).second, 2 * hi);
    }

    // Warp and weft materials: the given fiber models.
    EXPECT_NE(fiber_model_at<Thread>(s, rect.warp_material), nullptr);
    EXPECT_NE(fiber_model_at<Chiang>(s, rect.weft_material), nullptr);
    EXPECT_EQ(tube.warp_material, tube.weft_material);  // the unnamed bsdf for both
    const Chiang* hair = fiber_model_at<Chiang>(s, tube.warp_material);
    ASSERT_NE(hair, nullptr);
    EXPECT_FLOAT_EQ(hair->params().beta_m, 0.2f);
}

// scenes/fabric_cylinder.xml takes its yarns from the file `yarns` names: by default
// scenes/fabric_yarns.xml's thread BCSDF with the absorption given; with a capture's
// truth_yarns.xml, the plies its photos show.
TEST(SceneBuild, TheCylinderSceneWeavesTheYarnsOfItsYarnsFile) {
    const std::filesystem::path scenes =
        std::filesystem::path(LOOM_SOURCE_DIR) / "scenes";
    const std::filesystem::path cylinder = scenes / "fabric_cylinder.xml";
    const render::Scene thread =
        load_scene(cylinder, {{"res", "16"}, {"warp_sigma", "0.1, 0.2, 0.3"}});
    ASSERT_EQ(thread.fabrics.size(), 1u);
    const Thread* warp = fiber_model_at<Thread>(thread, thread.fabrics[0].warp_material);
    ASSERT_NE(warp, nullptr);
    EXPECT_FLOAT_EQ(warp->params().sigma_a[2], 0.3f);
    EXPECT_NE(fiber_model_at<Thread>(thread, thread.fabrics[0].weft_material), nullptr);

    TempDir dir("scene_build_yarns");
    std::ofstream(dir.path() / "hair.xml") << scene(
        "<bsdf type=\"hair\" id=\"warp\"><rgb name=\"sigma_a\" value=\"0.2, 0.5, "
        "1\"/></bsdf>\n"
        "<bsdf type=\"hair\" id=\"weft\"/>");
    const render::Scene hair = load_scene(
        cylinder, {{"res", "16"}, {"yarns", (dir.path() / "hair.xml").string()}});
    const Chiang* fiber = fiber_model_at<Chiang>(hair, hair.fabrics[0].warp_material);
    ASSERT_NE(fiber, nullptr);
    EXPECT_FLOAT_EQ(fiber->params().sigma_a[1], 0.5f);
    EXPECT_NE(fiber_model_at<Chiang>(hair, hair.fabrics[0].weft_material), nullptr);

    // A yarns file without a weft: the scene's reference to it names the line.
    std::ofstream(dir.path() / "warp_only.xml")
        << scene("<bsdf type=\"hair\" id=\"warp\"/>");
    try {
        load_scene(cylinder, {{"yarns", (dir.path() / "warp_only.xml").string()}});
        ADD_FAILURE() << "a yarns file without 'weft' was accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("weft"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("fabric_cylinder.xml:"), std::string::npos)
            << e.what();
    }
}

TEST(SceneBuild, FabricByReferenceIsSharedBetweenShapes) {
    TempDir dir("scene_build_fabric_ref");
    write_full_scene_files(dir);
    write_patch(dir);
    const render::Scene s = build(k_sensor + R"(
<bsdf type="thread" id="cotton"><string name="filename" value="cotton.json"/></bsdf>
<bsdf type="fabric" id="cloth">
    <string name="filename" value="plain.json"/>
    <float name="patch_u" value="0.05"/><float name="patch_v" value="0.1"/>
    <ref name="warp" id="cotton"/>
    <bsdf type="hair" name="weft"/>
</bsdf>
<shape type="rectangle"><ref id="cloth"/></shape>
<shape type="rectangle">
    <transform name="to_world"><translate z="1"/></transform>
    <ref id="cloth"/>
</shape>
<shape type="linearcurve">
    <string name="filename" value="curve.txt"/><ref id="cotton"/>
</shape>)",
                                  dir);
    ASSERT_EQ(s.fabrics.size(), 1u);
    ASSERT_EQ(s.shapes.size(), 3u);
    EXPECT_EQ(s.shapes[0].fabric, 0);
    EXPECT_EQ(s.shapes[1].fabric, 0);
    EXPECT_EQ(s.shapes[2].fabric, -1);
    // <ref name="warp"> copies the thread (the copy carries the name).
    EXPECT_NE(fiber_model_at<Thread>(s, s.fabrics[0].warp_material), nullptr);
    EXPECT_NE(fiber_model_at<Thread>(s, s.shapes[2].material), nullptr);
    EXPECT_NE(fiber_model_at<Chiang>(s, s.fabrics[0].weft_material), nullptr);
}

/// A `fabric` bsdf on plain.json with the properties \p props and the yarn bsdfs
/// \p yarns.
std::string fabric_bsdf(const std::string& props, const std::string& yarns) {
    return R"(<bsdf type="fabric"><string name="filename" value="plain.json"/>)" + props
           + yarns + "</bsdf>";
}

const std::string k_patch_size =
    R"(<float name="patch_u" value="0.05"/><float name="patch_v" value="0.1"/>)";

TEST(SceneBuild, FabricErrorsNameTheLine) {
    TempDir dir("scene_build_fabric_errors");
    write_full_scene_files(dir);
    write_patch(dir);
    dir.write("flat.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    nlohmann::json skew = nlohmann::json::parse(std::ifstream(dir.path() / "plain.json"));
    skew["lattice"]["a"][1] = 0.5;
    dir.write("skew.json", skew.dump());
    const std::string sensor = k_sensor + "\n";  // line 2; the rest from line 3
    const std::string fabric = fabric_bsdf(k_patch_size, k_thread_bsdf);
    const std::string hair_weft = R"(<bsdf type="hair" name="weft"/>)";

    // Shapes that cannot carry a fabric, and an emitting one.
    expect_error(sensor + "<shape type=\"sphere\">\n" + fabric + "</shape>", 3,
                 "shape 'sphere' is not a triangle mesh", dir);
    expect_error(sensor + "<shape type=\"obj\"><string name=\"filename\" "
                          "value=\"flat.obj\"/>\n"
                     + fabric + "</shape>",
                 3, "shape 'obj' has no UVs", dir);
    expect_error(sensor + "<shape type=\"linearcurve\"><string name=\"filename\" "
                          "value=\"curve.txt\"/>\n"
                     + fabric + "</shape>",
                 3, "shape 'linearcurve' is not a triangle mesh", dir);
    expect_error(sensor + "<shape type=\"patch\"><string name=\"filename\" "
                          "value=\"plain.json\"/>\n"
                     + fabric + "</shape>",
                 3, "shape 'patch' is not a triangle mesh", dir);
    expect_error(sensor + "<shape type=\"rectangle\">" + fabric
                     + "\n<emitter type=\"area\"/></shape>",
                 4, "with bsdf 'fabric' is not supported", dir);
    expect_error(sensor + "<shape type=\"rectangle\"><bsdf type=\"twosided\">\n" + fabric
                     + "</bsdf></shape>",
                 4, "cannot be nested in another bsdf", dir);

    // The fabric's own parameters.
    const std::string rect = sensor + "<shape type=\"rectangle\">\n";  // bsdf on line 4
    auto with = [&](const std::string& props, const std::string& yarns = k_thread_bsdf) {
        return rect + fabric_bsdf(props, yarns) + "</shape>";
    };
    expect_error(with(R"(<float name="patch_v" value="0.1"/>)"), 4,
                 "gives patch_v without patch_u: both, or neither", dir);
    expect_error(with(R"(<float name="patch_u" value="0.05"/>)"), 4,
                 "gives patch_u without patch_v: both, or neither", dir);
    expect_error(with(R"(<float name="patch_u" value="0.05"/>
        <float name="patch_v" value="0"/>)"),
                 5, "patch_v = 0 of bsdf 'fabric' must be finite and > 0", dir);
    // NaN stops the parser already, at the property's line.
    expect_error(with(R"(<float name="patch_u" value="nan"/>
        <float name="patch_v" value="0.1"/>)"),
                 4, "'nan' is not a finite number", dir);
    expect_error(with(R"(<float name="patch_u" value="-1"/>
        <float name="patch_v" value="0.1"/>)"),
                 4, "patch_u = -1 of bsdf 'fabric' must be finite", dir);
    for (const char* h : {"0", "-1", "10.5"})
        expect_error(
            with(k_patch_size + "\n<float name=\"height_scale\" value=\"" + h + "\"/>"),
            5, fmt::format("height_scale = {} of bsdf 'fabric' is outside (0, 10]", h),
            dir);
    expect_error(with(k_patch_size + "\n<float name=\"foo\" value=\"1\"/>"), 5,
                 "unsupported property 'foo' of bsdf 'fabric'", dir);
    expect_error(
        rect + R"(<bsdf type="fabric"><string name="filename" value="skew.json"/>)"
            + k_patch_size + k_thread_bsdf + "</bsdf></shape>",
        4, "needs a patch with lattice a = (ax, 0, 0) and b = (0, by, 0)", dir);

    // Its yarn bsdfs.
    expect_error(
        with(k_patch_size, R"(<bsdf type="diffuse" name="warp"/>)" + hair_weft), 4,
        "the warp yarns of bsdf 'fabric' need a fiber bsdf (hair or thread), not "
        "bsdf 'diffuse'",
        dir);
    expect_error(with(k_patch_size, R"(<bsdf type="hair" name="warp"/>)"), 4,
                 "bsdf 'fabric' has no bsdf for its weft yarns", dir);
    expect_error(with(k_patch_size, hair_weft + "\n<bsdf type=\"hair\" name=\"pile\"/>"),
                 5, "a bsdf inside bsdf 'fabric' is named 'warp', 'weft' or nothing",
                 dir);
    expect_error(with(k_patch_size, hair_weft + "\n" + fabric_bsdf(k_patch_size, "")), 5,
                 "cannot be nested in another bsdf", dir);
}

TEST(SceneBuild, BuiltFabricRendersInThePathTracer) {
    TempDir dir("scene_build_fabric_render");
    write_full_scene_files(dir);
    write_patch(dir);
    const render::Scene s = build(R"(<sensor type="perspective">
    <float name="fov" value="60"/>
    <transform name="to_world">
        <lookat origin="0, -3, 2" target="0, 0, 0.3" up="0, 0, 1"/>
    </transform>
    <film type="hdrfilm"><integer name="width" value="4"/><integer name="height" value="4"/></film>
    <sampler type="independent"><integer name="sample_count" value="4"/></sampler>
</sensor>
<emitter type="constant"/>)" + k_fabric_shapes,
                                  dir);
    EXPECT_NO_THROW(render::PathTracer{s});
    const render::RenderResult r = render::render(s, {.progress = false});
    ASSERT_EQ(r.image.pixels.size(), 16u);
    int cloth = 0;  // pixels darker than the sky (radiance 1): the yarns absorb
    for (const auto& p : r.image.pixels) {
        for (int c = 0; c < 3; ++c) EXPECT_TRUE(std::isfinite(p[c])) << p[c];
        cloth += int(p[0] + p[1] + p[2] < 2.9f);
    }
    EXPECT_GE(cloth, 2);
}

}  // namespace
}  // namespace loom::io
