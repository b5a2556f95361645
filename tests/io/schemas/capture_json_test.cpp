// loom.capture/1 (docs/capture.md): write_capture_file -> read_capture_file round trips
// (cameras, lights, bit-exact EXR images, masks, straight and curves threads),
// hand-written files (exposure, binarised masks, default fields, a lookat camera equal to
// the scene XML's), and every validation error as one line naming the file and the JSON
// path.

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <loom/core/error.h>
#include <loom/io/formats/image_file.h>
#include <loom/io/scene/scene_xml.h>
#include <loom/io/schemas/capture_json.h>
#include <loom/render/camera.h>
#include <loom/render/emitters.h>

#include "support/error_of.h"
#include "support/temp_dir.h"

namespace loom::io {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::error_of;
using test::TempDir;
using Pixel = Spectrum<float, 3>;

// ---------------------------------------------------------------------------------------
// Helpers

/// An image whose pixels all differ, with values a float keeps only bit by bit.
render::Image test_image(int w, int h, float seed) {
    render::Image image(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            image(x, y) = {seed + 0.1f * float(x) + 0.37f * float(y),
                           seed / 3.0f * float(x), 1.0f / float(1 + x + y)};
    return image;
}

/// A w x h image of one grey value.
render::Image grey_image(int w, int h, float value) {
    render::Image image(w, h);
    for (auto& p : image.pixels) p = Pixel(value);
    return image;
}

Eigen::Vector3d vec(const Point3<float>& p) {
    return {p.x, p.y, p.z};
}
Eigen::Vector3d vec(const Vec3f& v) {
    return {v.x, v.y, v.z};
}

/// A rectangular area light as read_capture_file makes them: corners center -+ x w/2
/// -+ y h/2 counter-clockwise seen from x cross y.
render::Shape rectangle_light(const Eigen::Vector3d& center, const Eigen::Vector3d& x,
                              const Eigen::Vector3d& y, double w, double h,
                              RGB radiance) {
    render::TriangleMesh mesh;
    const std::array<std::pair<int, int>, 4> corners = {
        {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}};
    for (const auto& [sx, sy] : corners) {
        const Eigen::Vector3d p = center + x * (sx * w / 2) + y * (sy * h / 2);
        mesh.positions.push_back({float(p.x()), float(p.y()), float(p.z())});
    }
    mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
    render::Shape s;
    s.geometry = mesh;
    s.emitted = radiance;
    return s;
}

double mesh_area(const render::TriangleMesh& m) {
    double area = 0;
    for (const auto& t : m.triangles)
        area += 0.5
                * (vec(m.positions[t[1]]) - vec(m.positions[t[0]]))
                      .cross(vec(m.positions[t[2]]) - vec(m.positions[t[0]]))
                      .norm();
    return area;
}

bool same_bits(const render::Image& a, const render::Image& b) {
    return a.width == b.width && a.height == b.height
           && std::memcmp(a.pixels.data(), b.pixels.data(),
                          a.pixels.size() * sizeof(a.pixels[0]))
                  == 0;
}

void expect_same_curves(const render::CurveSet& a, const render::CurveSet& b) {
    EXPECT_EQ(a.basis, b.basis);
    EXPECT_EQ(a.points, b.points);
    EXPECT_EQ(a.radii, b.radii);
    EXPECT_EQ(a.strand_begin, b.strand_begin);
}

inverse::StraightThread test_thread() {
    inverse::StraightThread t;
    t.start = {0, -3, 0};
    t.end = {0.5, 3, 0.25};
    t.thread_radius = 0.1;
    t.plies = 3;
    t.pitch = -0.8;
    return t;
}

/// Two photos (the first with a mask) lit by every light type, a straight thread.
inverse::Capture test_capture() {
    inverse::Capture c;
    c.thread = inverse::straight_thread_curves(test_thread());
    c.thread_radius = test_thread().thread_radius;

    inverse::Photo front;
    front.name = "front";
    front.image = test_image(5, 4, 0.25f);
    front.mask = grey_image(5, 4, 0);
    (*front.mask)(1, 2) = Pixel(1);
    (*front.mask)(4, 0) = Pixel(1);
    front.camera.to_world = render::look_at({3, -2, 10}, {0, 0.5, 0}, {0, 1, 0});
    front.camera.fov_deg = 20.5;
    front.camera.width = 5;
    front.camera.height = 4;
    front.lights.push_back(render::PointLight{{1.5f, 2.25f, -3.1f}, RGB(10, 20, 30.5)});
    const Eigen::Vector3d d = Eigen::Vector3d(0.3, -1, 0.2).normalized();
    front.lights.push_back(render::DirectionalLight{
        {Float(d.x()), Float(d.y()), Float(d.z())}, RGB(1, 0.5, 0.25)});
    front.emitters.push_back(
        rectangle_light({0, 5, 0.5}, {1, 0, 0}, {0, 0, 1}, 2, 0.5, RGB(3, 2, 1)));

    inverse::Photo side;
    side.name = "side";
    side.image = test_image(3, 6, -0.5f);
    Eigen::Affine3d m(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
    m.translation() = Eigen::Vector3d(0.1, -7.3, 2.2);
    side.camera.to_world = m.matrix();
    side.camera.fov_deg = 33;
    side.camera.fov_along_x = false;
    side.camera.filter = render::PixelFilter::Box;
    side.camera.width = 3;
    side.camera.height = 6;
    side.lights.push_back(render::ConstantLight{RGB(0.1, 0.2, 0.3)});
    const Eigen::Vector3d x = Eigen::Vector3d(1, 1, 0).normalized();
    const Eigen::Vector3d y = Eigen::Vector3d(-1, 1, 1).normalized();
    side.emitters.push_back(rectangle_light({-2, 1, 3}, x, y, 1.5, 0.75, RGB(7, 7, 7)));

    c.photos = {front, side};
    return c;
}

// ---------------------------------------------------------------------------------------
// Round trips

TEST(CaptureFile, RoundTripsCamerasLightsImagesAndAStraightThread) {
    TempDir dir("capture_round_trip");
    const inverse::Capture written = test_capture();
    write_capture_file(dir.path() / "capture.json", written, test_thread());
    EXPECT_TRUE(fs::exists(dir.path() / "front.exr"));
    EXPECT_TRUE(fs::exists(dir.path() / "front_mask.png"));
    EXPECT_TRUE(fs::exists(dir.path() / "side.exr"));
    EXPECT_FALSE(fs::exists(dir.path() / "side_mask.png"));
    EXPECT_FALSE(fs::exists(dir.path() / "capture_plies.txt"));

    const inverse::Capture read = read_capture_file(dir.path() / "capture.json");
    expect_same_curves(read.thread, inverse::straight_thread_curves(test_thread()));
    EXPECT_EQ(read.thread_radius, 0.1);
    ASSERT_EQ(read.photos.size(), 2u);
    for (std::size_t i = 0; i < 2; ++i) {
        SCOPED_TRACE(written.photos[i].name);
        const inverse::Photo &a = written.photos[i], &b = read.photos[i];
        EXPECT_EQ(a.name, b.name);
        EXPECT_TRUE(same_bits(a.image, b.image));
        EXPECT_TRUE(a.camera.to_world == b.camera.to_world) << b.camera.to_world;
        EXPECT_EQ(a.camera.fov_deg, b.camera.fov_deg);
        EXPECT_EQ(a.camera.fov_along_x, b.camera.fov_along_x);
        EXPECT_EQ(a.camera.filter, b.camera.filter);
        EXPECT_EQ(b.camera.width, a.image.width);
        EXPECT_EQ(b.camera.height, a.image.height);
        EXPECT_EQ(a.lights.size(), b.lights.size());
        ASSERT_EQ(b.emitters.size(), 1u);
    }
    ASSERT_TRUE(read.photos[0].mask.has_value());
    EXPECT_TRUE(same_bits(*written.photos[0].mask, *read.photos[0].mask));
    EXPECT_FALSE(read.photos[1].mask.has_value());

    const auto& point = std::get<render::PointLight>(read.photos[0].lights.at(0));
    EXPECT_EQ(point.position, (Point3<float>{1.5f, 2.25f, -3.1f}));
    EXPECT_EQ(point.intensity, RGB(10, 20, 30.5));
    const auto& sun = std::get<render::DirectionalLight>(read.photos[0].lights.at(1));
    const auto& sun0 = std::get<render::DirectionalLight>(written.photos[0].lights[1]);
    EXPECT_NEAR((vec(sun.direction) - vec(sun0.direction)).norm(), 0, 1e-6);
    EXPECT_EQ(sun.irradiance, RGB(1, 0.5, 0.25));
    const auto& sky = std::get<render::ConstantLight>(read.photos[1].lights.at(0));
    EXPECT_EQ(sky.radiance, RGB(0.1, 0.2, 0.3));
}

TEST(CaptureFile, AreaLightsComeBackAsRectanglesFacingTheirNormal) {
    TempDir dir("capture_area");
    const inverse::Capture written = test_capture();
    write_capture_file(dir.path() / "capture.json", written, test_thread());
    const inverse::Capture read = read_capture_file(dir.path() / "capture.json");
    const std::array<double, 2> areas = {2 * 0.5, 1.5 * 0.75};
    const std::array<Eigen::Vector3d, 2> normals = {
        Eigen::Vector3d(0, -1, 0), Eigen::Vector3d(1, 1, 0).normalized().cross(
                                       Eigen::Vector3d(-1, 1, 1).normalized())};
    for (std::size_t i = 0; i < 2; ++i) {
        SCOPED_TRACE(i);
        const render::Shape& a = written.photos[i].emitters[0];
        const render::Shape& b = read.photos[i].emitters[0];
        const auto& mesh = std::get<render::TriangleMesh>(b.geometry);
        EXPECT_NEAR(mesh_area(mesh), areas[i], 1e-5);
        for (std::uint32_t t = 0; t < 2; ++t)
            EXPECT_NEAR((vec(render::triangle_normal(mesh, t)) - normals[i]).norm(), 0,
                        1e-5);
        const auto& mesh0 = std::get<render::TriangleMesh>(a.geometry);
        for (std::size_t k = 0; k < 4; ++k)
            EXPECT_NEAR((vec(mesh.positions[k]) - vec(mesh0.positions[k])).norm(), 0,
                        1e-5);
        EXPECT_EQ(b.emitted, a.emitted);
        EXPECT_EQ(b.material, 0);
        EXPECT_TRUE(b.is_emitter());
    }
}

TEST(CaptureFile, RoundTripsACurvesThread) {
    TempDir dir("capture_curves");
    inverse::Capture written = test_capture();
    render::CurveSet curves;
    curves.basis = render::CurveBasis::Linear;
    curves.points = {{0, 0, 0}, {0.1f, 1, 0}, {1, 2, 3}, {4, 5, 6}, {7, 8.5f, 9}};
    curves.radii = {0.01f, 0.02f, 0.03f, 0.04f, 1.0f / 3};
    curves.strand_begin = {0, 3};
    written.thread = curves;
    written.thread_radius = 0.25;
    write_capture_file(dir.path() / "shot.json", written, std::nullopt);
    ASSERT_TRUE(fs::exists(dir.path() / "shot_plies.txt"));
    const inverse::Capture read = read_capture_file(dir.path() / "shot.json");
    expect_same_curves(read.thread, curves);
    EXPECT_EQ(read.thread_radius, 0.25);
}

// ---------------------------------------------------------------------------------------
// Hand-written files

/// The images base_capture names, written into \p dir.
void write_base_images(const TempDir& dir) {
    write_image(dir.path() / "a.exr", test_image(4, 3, 0.5f));
    render::Image mask = grey_image(4, 3, 0.4f);
    mask(2, 1) = Pixel(0.6f);
    mask(3, 2) = {1.0f, 0.4f, 0.2f};  // mean 0.533: counts
    write_image(dir.path() / "a_mask.exr", mask);
    write_image(dir.path() / "b.exr", grey_image(6, 2, 0.25f));
}

/// A valid capture: photo a (masked, exposure 1, lookat camera, every light type), photo
/// b (to_world camera), a straight thread.
json base_capture() {
    return json::parse(R"({
      "schema": "loom.capture/1", "units": "mm",
      "thread": {"type": "straight", "start": [0, -3, 0], "end": [0, 3, 0],
                 "radius": 0.1, "plies": 2, "ply_radius": 0, "pitch": 0.8},
      "photos": [
        {"name": "a", "image": "a.exr", "exposure": 1, "mask": "a_mask.exr",
         "camera": {"fov": 20, "origin": [0.3, -1, 10], "target": [0, 0, 0],
                    "up": [0, 1, 0]},
         "lights": [{"type": "point", "position": [1, 2, 3], "intensity": [10, 10, 10]},
                    {"type": "directional", "direction": [0, 0, -2],
                     "irradiance": [1, 1, 1]},
                    {"type": "area", "center": [0, 5, 0], "normal": [0, -1, 0],
                     "size": [2, 1], "radiance": [3, 3, 3]},
                    {"type": "constant", "radiance": [0.1, 0.1, 0.1]}]},
        {"name": "b", "image": "b.exr",
         "camera": {"fov": 30, "fov_axis": "y",
                    "to_world": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, -10, 0, 0, 0, 1]},
         "lights": [{"type": "constant", "radiance": [1, 1, 1]}]}]})");
}

fs::path write_json(const TempDir& dir, const json& j) {
    return dir.write("capture.json", j.dump(2));
}

TEST(CaptureFile, ReadsAHandWrittenFile) {
    TempDir dir("capture_hand");
    write_base_images(dir);
    const inverse::Capture c = read_capture_file(write_json(dir, base_capture()));
    ASSERT_EQ(c.photos.size(), 2u);
    const inverse::Photo& a = c.photos[0];
    // exposure 1: twice the stored values.
    const render::Image stored = test_image(4, 3, 0.5f);
    EXPECT_EQ(a.image(3, 2)[0], 2 * stored(3, 2)[0]);
    EXPECT_EQ(a.camera.width, 4);
    EXPECT_EQ(a.camera.height, 3);
    EXPECT_TRUE(a.camera.fov_along_x);
    EXPECT_EQ(a.camera.filter, render::PixelFilter::Gaussian);
    // The mask is binarised on the mean of the channels.
    ASSERT_TRUE(a.mask.has_value());
    EXPECT_EQ((*a.mask)(2, 1), Pixel(1));
    EXPECT_EQ((*a.mask)(3, 2), Pixel(1));
    EXPECT_EQ((*a.mask)(0, 0), Pixel(0));
    // Area lights go to emitters, the others to lights, in order.
    ASSERT_EQ(a.lights.size(), 3u);
    EXPECT_TRUE(std::holds_alternative<render::ConstantLight>(a.lights[2]));
    const auto& sun = std::get<render::DirectionalLight>(a.lights[1]);
    EXPECT_EQ(sun.direction, (Vec3f{0, 0, -1}));
    ASSERT_EQ(a.emitters.size(), 1u);
    const auto& mesh = std::get<render::TriangleMesh>(a.emitters[0].geometry);
    EXPECT_NEAR(mesh_area(mesh), 2, 1e-6);
    EXPECT_NEAR(
        (vec(render::triangle_normal(mesh, 1)) - Eigen::Vector3d(0, -1, 0)).norm(), 0,
        1e-6);
    const inverse::Photo& b = c.photos[1];
    EXPECT_FALSE(b.camera.fov_along_x);
    EXPECT_EQ(b.camera.to_world(2, 3), -10);
    EXPECT_EQ(b.camera.width, 6);
    EXPECT_FALSE(b.mask.has_value());
}

TEST(CaptureFile, LookatCameraMatchesTheSceneXmlLookat) {
    TempDir dir("capture_lookat");
    write_base_images(dir);
    json j = base_capture();
    for (const bool with_up : {true, false}) {
        SCOPED_TRACE(with_up);
        json& camera = j["photos"][0]["camera"];
        camera = {
            {"fov", 20}, {"origin", {0.3, -1.25, 10}}, {"target", {0.1, 0.2, -0.7}}};
        std::string xml_up;
        if (with_up) {
            camera["up"] = {0.2, 1, 0.1};
            xml_up = R"( up="0.2, 1, 0.1")";
        }
        const inverse::Capture c = read_capture_file(write_json(dir, j));
        const auto root = parse_scene_string(
            R"(<scene version="3.0.0"><sensor type="perspective"><transform name="to_world">)"
            R"(<lookat origin="0.3, -1.25, 10" target="0.1, 0.2, -0.7")"
                + xml_up + "/></transform></sensor></scene>",
            dir.path());
        const Matrix4 xml = root->children.at(0)->get_transform("to_world");
        EXPECT_TRUE(c.photos[0].camera.to_world == xml) << c.photos[0].camera.to_world;
        // The camera looks from origin towards target.
        const Eigen::Vector3d d = Eigen::Vector3d(-0.2, 1.45, -10.7).normalized();
        EXPECT_NEAR((c.photos[0].camera.to_world.block<3, 1>(0, 2) - d).norm(), 0, 1e-12);
    }
}

TEST(CaptureFile, ReadsTheCurveFileOfACurvesThread) {
    TempDir dir("capture_curve_file");
    write_base_images(dir);
    dir.write("plies.txt",
              "0 0 0 0.05\n0 1 0 0.05\n0 2 0 0.05\n0 3 0 0.06\n\n"
              "1 0 0 0.05\n1 1 0.5 0.05\n");
    json j = base_capture();
    j["thread"] = {{"type", "curves"},
                   {"filename", "plies.txt"},
                   {"basis", "linear"},
                   {"radius", 0.12}};
    const inverse::Capture c = read_capture_file(write_json(dir, j));
    EXPECT_EQ(c.thread.basis, render::CurveBasis::Linear);
    EXPECT_EQ(c.thread.strand_begin, (std::vector<std::uint32_t>{0, 4}));
    ASSERT_EQ(c.thread.points.size(), 6u);
    EXPECT_EQ(c.thread.points[5], (Point3<float>{1, 1, 0.5f}));
    EXPECT_EQ(c.thread.radii[3], 0.06f);
    EXPECT_EQ(c.thread_radius, 0.12);
}

// ---------------------------------------------------------------------------------------
// Validation

/// A broken variant of base_capture: what to change, where the error is (after the file
/// name) and a part of its message.
struct BadCase {
    const char* name;
    std::function<void(json&)> change;
    std::string where;
    std::string message;
};

json& photo_a(json& j) {
    return j["photos"][0];
}
json& light(json& j, int i) {
    return j["photos"][0]["lights"][i];
}

const std::vector<BadCase>& bad_cases() {
    static const std::vector<BadCase> cases = {
        {"wrong schema", [](json& j) { j["schema"] = "loom.patch/1"; }, "",
         "not a loom.capture/1 file"},
        {"unknown top field", [](json& j) { j["extra"] = 1; }, "",
         "unknown field \"extra\""},
        {"other units", [](json& j) { j["units"] = "m"; }, ": units", "expected \"mm\""},
        {"no photos field", [](json& j) { j.erase("photos"); }, "",
         "missing field 'photos'"},
        {"no photo", [](json& j) { j["photos"] = json::array(); }, ": photos",
         "expected 1 to 64 photos, got 0"},
        {"65 photos",
         [](json& j) {
             for (int i = 0; i < 63; ++i) j["photos"].push_back(j["photos"][1]);
         },
         ": photos", "expected 1 to 64 photos, got 65"},
        {"photos not an array", [](json& j) { j["photos"] = 3; }, ": photos",
         "expected an array"},
        {"photo not an object", [](json& j) { j["photos"][1] = "b"; }, ": photos[1]",
         "expected an object"},
        {"fov too large", [](json& j) { j["photos"][1]["camera"]["fov"] = 180; },
         ": photos[1].camera.fov", "expected a number in (0, 180)"},
        {"fov a string", [](json& j) { j["photos"][1]["camera"]["fov"] = "wide"; },
         ": photos[1].camera.fov", "expected a number"},
        {"fov a boolean", [](json& j) { j["photos"][1]["camera"]["fov"] = true; },
         ": photos[1].camera.fov", "expected a number"},
        {"fov missing", [](json& j) { j["photos"][1]["camera"].erase("fov"); },
         ": photos[1].camera", "missing field 'fov'"},
        {"fov_axis z", [](json& j) { j["photos"][1]["camera"]["fov_axis"] = "z"; },
         ": photos[1].camera.fov_axis", "expected \"x\" or \"y\""},
        {"filter unknown", [](json& j) { j["photos"][1]["camera"]["filter"] = "tent"; },
         ": photos[1].camera.filter", "expected \"gaussian\" or \"box\""},
        {"to_world of 15",
         [](json& j) { j["photos"][1]["camera"]["to_world"].erase(15); },
         ": photos[1].camera.to_world", "expected 16 numbers"},
        {"to_world singular",
         [](json& j) { j["photos"][1]["camera"]["to_world"][0] = 0; },
         ": photos[1].camera.to_world", "invertible"},
        {"to_world projective",
         [](json& j) { j["photos"][1]["camera"]["to_world"][14] = 1; },
         ": photos[1].camera.to_world", "last row 0 0 0 1"},
        {"to_world and origin",
         [](json& j) {
             j["photos"][1]["camera"]["origin"] = {0, 0, 1};
         },
         ": photos[1].camera", "not both"},
        {"no origin", [](json& j) { photo_a(j)["camera"].erase("origin"); },
         ": photos[0].camera", "missing field 'origin'"},
        {"origin at target",
         [](json& j) {
             photo_a(j)["camera"]["target"] = {0.3, -1, 10};
         },
         ": photos[0].camera", "same point"},
        {"up along the view",
         [](json& j) {
             photo_a(j)["camera"]["up"] = {-0.3, 1, -10};
         },
         ": photos[0].camera", "parallel"},
        {"origin of 2",
         [](json& j) {
             photo_a(j)["camera"]["origin"] = {0, 1};
         },
         ": photos[0].camera.origin", "expected 3 numbers"},
        {"origin huge", [](json& j) { photo_a(j)["camera"]["origin"][2] = 1e300; },
         ": photos[0].camera.origin[2]", "expected a number in"},
        {"to_world entry huge",
         [](json& j) {
             json& c = photo_a(j)["camera"];
             for (const char* key : {"origin", "target", "up"}) c.erase(key);
             c["to_world"] = {-1e308, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
         },
         ": photos[0].camera.to_world[0]",
         "-1e+308 is out of range: expected a number in [-1e+15, 1e+15]"},
        {"null fov (NaN as nlohmann writes it)",
         [](json& j) { photo_a(j)["camera"]["fov"] = nullptr; }, ": photos[0].camera.fov",
         "expected a number"},
        {"unknown photo field", [](json& j) { photo_a(j)["exposre"] = 1; }, ": photos[0]",
         "unknown field \"exposre\""},
        {"exposure out of range", [](json& j) { photo_a(j)["exposure"] = 100; },
         ": photos[0].exposure", "expected a number in [-64, 64]"},
        {"name missing", [](json& j) { photo_a(j).erase("name"); }, ": photos[0]",
         "missing field 'name'"},
        {"name a number", [](json& j) { photo_a(j)["name"] = 7; }, ": photos[0]",
         "field 'name' has the wrong type"},
        {"name with a slash", [](json& j) { photo_a(j)["name"] = "a/b"; },
         ": photos[0].name", "a photo name is"},
        {"name repeated", [](json& j) { j["photos"][1]["name"] = "a"; },
         ": photos[1].name", "photos[0] has the same name"},
        {"image missing", [](json& j) { photo_a(j)["image"] = "none.exr"; },
         ": photos[0].image", "none.exr"},
        {"image too large", [](json& j) { photo_a(j)["image"] = "wide.exr"; },
         ": photos[0].image", "at most 8192 per side"},
        {"mask of another size", [](json& j) { photo_a(j)["mask"] = "b.exr"; },
         ": photos[0].mask", "the mask is 6 x 2 pixels, the image 4 x 3"},
        {"no lights", [](json& j) { photo_a(j)["lights"] = json::array(); },
         ": photos[0].lights", "expected 1 to 64 lights, got 0"},
        {"light without type", [](json& j) { light(j, 0).erase("type"); },
         ": photos[0].lights[0]", "missing field 'type'"},
        {"unknown light type", [](json& j) { light(j, 0)["type"] = "spot"; },
         ": photos[0].lights[0].type", "expected \"point\", \"directional\""},
        {"negative intensity", [](json& j) { light(j, 0)["intensity"][0] = -1; },
         ": photos[0].lights[0].intensity[0]", "expected a number in [0, 1e+15]"},
        {"black intensity",
         [](json& j) {
             light(j, 0)["intensity"] = {0, 0, 0};
         },
         ": photos[0].lights[0].intensity", "not black"},
        {"point light field of another",
         [](json& j) {
             light(j, 0)["radiance"] = {1, 1, 1};
         },
         ": photos[0].lights[0]", "unknown field \"radiance\""},
        {"zero direction",
         [](json& j) {
             light(j, 1)["direction"] = {0, 0, 0};
         },
         ": photos[0].lights[1].direction", "expected a non-zero vector"},
        {"zero area size", [](json& j) { light(j, 2)["size"][0] = 0; },
         ": photos[0].lights[2].size[0]", "expected a number in (0, 1e+15]"},
        {"area size of 3",
         [](json& j) {
             light(j, 2)["size"] = {1, 2, 3};
         },
         ": photos[0].lights[2].size", "expected 2 numbers"},
        {"zero area normal",
         [](json& j) {
             light(j, 2)["normal"] = {0, 0, 0};
         },
         ": photos[0].lights[2].normal", "expected a non-zero vector"},
        {"area up along normal",
         [](json& j) {
             light(j, 2)["up"] = {0, 2, 0};
         },
         ": photos[0].lights[2].up", "not parallel to normal"},
        {"area without radiance", [](json& j) { light(j, 2).erase("radiance"); },
         ": photos[0].lights[2]", "missing field 'radiance'"},
        {"constant radiance of 2",
         [](json& j) {
             light(j, 3)["radiance"] = {1, 1};
         },
         ": photos[0].lights[3].radiance", "expected 3 numbers"},
        {"no thread", [](json& j) { j.erase("thread"); }, "", "missing field 'thread'"},
        {"unknown thread type", [](json& j) { j["thread"]["type"] = "spiral"; },
         ": thread.type", "expected \"straight\" or \"curves\""},
        {"zero thread radius", [](json& j) { j["thread"]["radius"] = 0; },
         ": thread.radius", "expected a number in (0, 1e+15]"},
        {"negative thread radius", [](json& j) { j["thread"]["radius"] = -0.1; },
         ": thread.radius", "expected a number in (0, 1e+15]"},
        {"fractional plies", [](json& j) { j["thread"]["plies"] = 2.5; },
         ": thread.plies", "expected an integer in [1, 16]"},
        {"17 plies", [](json& j) { j["thread"]["plies"] = 17; }, ": thread.plies",
         "expected an integer in [1, 16]"},
        {"ply radius above the thread's",
         [](json& j) { j["thread"]["ply_radius"] = 0.2; }, ": thread.ply_radius",
         "expected a number in [0, 0.1]"},
        {"zero pitch", [](json& j) { j["thread"]["pitch"] = 0; }, ": thread.pitch",
         "non-zero"},
        {"a thread of 65536 turns (a dense fit of 500,000 control points)",
         [](json& j) {
             j["thread"]["end"] = {0, 0, 65536};
             j["thread"]["pitch"] = 1;
         },
         ": thread",
         "the plies make 65536 turns (axis length 65536 / pitch 1); at most 100 are "
         "supported"},
        {"end at start",
         [](json& j) {
             j["thread"]["end"] = {0, -3, 0};
         },
         ": thread.end", "other than start"},
        {"curves without file",
         [](json& j) {
             j["thread"] = {
                 {"type", "curves"}, {"filename", "none.txt"}, {"radius", 0.1}};
         },
         ": thread.filename", "none.txt"},
        {"curves basis unknown",
         [](json& j) {
             j["thread"] = {{"type", "curves"},
                            {"filename", "none.txt"},
                            {"basis", "bezier"},
                            {"radius", 0.1}};
         },
         ": thread.basis", "expected \"bspline\" or \"linear\""},
    };
    return cases;
}

TEST(CaptureFile, EveryBadFieldIsAOneLineErrorNamingItsPath) {
    TempDir dir("capture_errors");
    write_base_images(dir);
    write_image(dir.path() / "wide.exr", grey_image(8193, 1, 0.5f));
    const fs::path file = dir.path() / "capture.json";
    for (const BadCase& c : bad_cases()) {
        SCOPED_TRACE(c.name);
        json j = base_capture();
        c.change(j);
        write_json(dir, j);
        const Error e = error_of([&] { read_capture_file(file); });
        EXPECT_EQ(e.where(), file.string() + c.where);
        EXPECT_NE(e.message().find(c.message), std::string::npos) << e.message();
        EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    }
}

TEST(CaptureFile, NaNIsAnErrorNamingTheFile) {
    TempDir dir("capture_nan");
    write_base_images(dir);
    std::string text = base_capture().dump();
    const std::size_t at = text.find("\"fov\":20");
    ASSERT_NE(at, std::string::npos);
    text.replace(at, 8, "\"fov\":NaN");
    const fs::path file = dir.write("capture.json", text);
    const Error e = error_of([&] { read_capture_file(file); });
    EXPECT_EQ(e.where(), file.string());
    EXPECT_NE(e.message().find("not valid JSON"), std::string::npos) << e.message();
}

TEST(CaptureFile, TheBaseOfTheBadCasesIsValid) {
    TempDir dir("capture_base");
    write_base_images(dir);
    EXPECT_EQ(read_capture_file(write_json(dir, base_capture())).photos.size(), 2u);
}

// ---------------------------------------------------------------------------------------
// What the writer refuses

TEST(CaptureFile, WriterRefusesWhatTheFormatCannotHold) {
    TempDir dir("capture_write_errors");
    const fs::path file = dir.path() / "capture.json";
    const std::vector<std::pair<std::string, std::function<void(inverse::Capture&)>>>
        cases = {
            {"environment map",
             [](inverse::Capture& c) {
                 c.photos[0].lights.push_back(render::EnvMapLight(
                     grey_image(2, 1, 1), Eigen::Matrix3d::Identity(), 1));
             }},
            {"differ in size", [](inverse::Capture& c) { c.photos[1].camera.width = 4; }},
            {"differ in size",
             [](inverse::Capture& c) { c.photos[0].mask = grey_image(1, 1, 1); }},
            {"not a rectangle",
             [](inverse::Capture& c) {
                 auto& mesh =
                     std::get<render::TriangleMesh>(c.photos[0].emitters[0].geometry);
                 mesh.positions[2].x += 0.5f;
             }},
            {"two-triangle rectangle",
             [](inverse::Capture& c) { c.photos[0].emitters[0].material = 2; }},
            {"named 'front'", [](inverse::Capture& c) { c.photos[1].name = "front"; }},
            {"a photo name is", [](inverse::Capture& c) { c.photos[1].name = "../x"; }},
            {"1 to 64 photos", [](inverse::Capture& c) { c.photos.clear(); }},
            {"not the straight thread",
             [](inverse::Capture& c) { c.thread_radius = 0.2; }},
            {"NaN",
             [](inverse::Capture& c) {
                 std::get<render::PointLight>(c.photos[0].lights[0]).intensity[1] = NAN;
             }},
            {"NaN", [](inverse::Capture& c) { c.photos[1].image(0, 0)[2] = INFINITY; }},
        };
    for (const auto& [message, change] : cases) {
        SCOPED_TRACE(message);
        inverse::Capture c = test_capture();
        change(c);
        const Error e = error_of([&] { write_capture_file(file, c, test_thread()); });
        EXPECT_EQ(e.where(), file.string());
        EXPECT_NE(e.message().find(message), std::string::npos) << e.message();
        EXPECT_FALSE(fs::exists(file));
        EXPECT_FALSE(fs::exists(dir.path() / "front.exr"));
    }
}

}  // namespace
}  // namespace loom::io
