// parse_scene_file / parse_scene_string on hand-written Mitsuba 3 scenes: a scene of
// every supported plugin, lookat and transform composition against hand
// computations, defaults and $substitution, includes, refs, the typed getters and the
// unused-property check, and errors that carry the right file:line; write_scene_xml by
// round trips (parse, write, parse gives the same tree, bit for bit).

#include <Eigen/Geometry>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <loom/core/error.h>
#include <loom/io/scene/scene_xml.h>

#include "support/error_of.h"
#include "support/temp_dir.h"

namespace loom::io {
namespace {

using test::error_of;
using test::TempDir;
using ObjectPtr = std::shared_ptr<const SceneObject>;

/// A scene whose \p body starts on line 2.
std::string scene(const std::string& body) {
    return "<scene version=\"3.0.0\">\n" + body + "\n</scene>\n";
}

ObjectPtr parse(const std::string& text, const SceneDefines& defines = {}) {
    return parse_scene_string(text, "/scenes", defines);
}

Error parse_error(const std::string& text, const SceneDefines& defines = {}) {
    return error_of([&] { parse(text, defines); });
}

Eigen::Vector3d apply(const Matrix4& m, const Eigen::Vector3d& p) {
    return (m * p.homogeneous()).head<3>();
}

/// The `to_world` of the first shape of a scene with \p ops inside its transform.
Matrix4 to_world(const std::string& ops) {
    ObjectPtr s = parse(scene("<shape type=\"sphere\"><transform name=\"to_world\">" + ops
                              + "</transform></shape>"));
    return s->children.at(0)->get_transform("to_world");
}

void expect_near(const Eigen::Vector3d& actual, const Eigen::Vector3d& expected) {
    EXPECT_NEAR((actual - expected).norm(), 0, 1e-12) << actual.transpose();
}

const char* const FormatsScene = R"(<scene version="3.0.0">
  <default name="spp" value="64"/>
  <integrator type="path"><integer name="max_depth" value="-1"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="30"/>
    <transform name="to_world"><lookat origin="0,0,5" target="0,0,0" up="0,1,0"/></transform>
    <sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>
    <film type="hdrfilm"><integer name="width" value="512"/><integer name="height" value="512"/>
      <rfilter type="gaussian"/></film>
  </sensor>
  <emitter type="constant"><rgb name="radiance" value="1.0"/></emitter>
  <bsdf type="hair" id="thread"><float name="longitudinal_roughness" value="0.3"/>
     <float name="azimuthal_roughness" value="0.3"/><float name="scale_tilt" value="2"/>
     <float name="int_ior" value="1.55"/><rgb name="sigma_a" value="0.2,0.3,0.4"/></bsdf>
  <shape type="bsplinecurve"><string name="filename" value="plies.txt"/><ref id="thread"/></shape>
  <shape type="cylinder"><point name="p0" value="0,0,0"/><point name="p1" value="0,1,0"/>
     <float name="radius" value="0.5"/><ref id="thread"/></shape>
  <shape type="obj"><string name="filename" value="macro.obj"/></shape>
</scene>
)";

TEST(SceneXml, ParsesTheFormatsScene) {
    TempDir dir("scene_xml_formats");
    ObjectPtr s = parse_scene_file(dir.write("scene.xml", FormatsScene));
    EXPECT_EQ(s->category, "scene");
    std::vector<std::string> categories;
    for (const auto& c : s->children) categories.push_back(c->category + ":" + c->type);
    EXPECT_EQ(categories,
              (std::vector<std::string>{
                  "integrator:path", "sensor:perspective", "emitter:constant",
                  "bsdf:hair", "shape:bsplinecurve", "shape:cylinder", "shape:obj"}));
    EXPECT_EQ(s->children[0]->get_int("max_depth"), -1);

    const SceneObject& sensor = *s->children[1];
    EXPECT_EQ(sensor.get_float("fov"), 30);
    EXPECT_EQ(sensor.where.str(), (dir.path() / "scene.xml").string() + ":4");
    expect_near(apply(sensor.get_transform("to_world"), {0, 0, 1}), {0, 0, 4});
    EXPECT_EQ(sensor.children_of("sampler").at(0)->get_int("sample_count"), 64);
    ObjectPtr film = sensor.children_of("film").at(0);
    EXPECT_EQ(film->get_int("width"), 512);
    EXPECT_EQ(film->get_int("height"), 512);
    EXPECT_EQ(film->children_of("rfilter").at(0)->type, "gaussian");

    EXPECT_EQ(s->children[2]->get_rgb("radiance"), RGB(1, 1, 1));
    ObjectPtr hair = s->children[3];
    EXPECT_EQ(hair->id, "thread");
    EXPECT_EQ(hair->get_float("longitudinal_roughness"), 0.3);
    EXPECT_EQ(hair->get_float("azimuthal_roughness"), 0.3);
    EXPECT_EQ(hair->get_float("scale_tilt"), 2);
    EXPECT_EQ(hair->get_float("int_ior"), 1.55);
    EXPECT_EQ(hair->get_rgb("sigma_a"), RGB(Float(0.2), Float(0.3), Float(0.4)));
    EXPECT_NO_THROW(hair->check_all_used());

    const SceneObject& curve = *s->children[4];
    EXPECT_EQ(curve.get_string("filename"), (dir.path() / "plies.txt").string());
    EXPECT_EQ(curve.children.at(0), hair);  // the ref shares the bsdf
    const SceneObject& cylinder = *s->children[5];
    EXPECT_EQ(cylinder.get_point("p1"), Point3<double>(0, 1, 0));
    EXPECT_EQ(cylinder.get_float("radius"), 0.5);
    EXPECT_EQ(cylinder.children.at(0), hair);
    EXPECT_EQ(s->children[6]->get_string("filename"),
              (dir.path() / "macro.obj").string());
}

TEST(SceneXml, LookatFollowsMitsubasLookAt) {
    // Mitsuba's columns [left, up, dir, origin]: dir = (0,0,-1), left = up x dir =
    // (-1,0,0).
    Matrix4 expected;
    expected << -1, 0, 0, 0,  //
        0, 1, 0, 0,           //
        0, 0, -1, 5,          //
        0, 0, 0, 1;
    Matrix4 m = to_world(R"(<lookat origin="0, 0, 5" target="0 0 0" up="0,1,0"/>)");
    EXPECT_NEAR((m - expected).norm(), 0, 1e-12) << m;
    expect_near(apply(m, {0, 0, 1}), {0, 0, 4});  // 1 unit in front of the camera

    // Looking along +z with y up is a pure translation.
    Matrix4 t = to_world(R"(<lookat origin="1,2,3" target="1,2,9" up="0,1,0"/>)");
    EXPECT_NEAR((t.block<3, 3>(0, 0) - Eigen::Matrix3d::Identity()).norm(), 0, 1e-12);
    expect_near(t.block<3, 1>(0, 3), {1, 2, 3});
}

TEST(SceneXml, LookatWithoutUpChoosesAPerpendicularOne) {
    Matrix4 m = to_world(R"(<lookat origin="0,0,0" target="1,1,1"/>)");
    Eigen::Matrix3d r = m.block<3, 3>(0, 0);
    EXPECT_NEAR((r.transpose() * r - Eigen::Matrix3d::Identity()).norm(), 0, 1e-12);
    EXPECT_NEAR(r.determinant(), 1, 1e-12);
    expect_near(r.col(2), Eigen::Vector3d(1, 1, 1).normalized());
}

TEST(SceneXml, DegenerateLookatIsAnError) {
    Error parallel =
        parse_error(scene("<sensor type=\"perspective\"><transform name=\"to_world\">\n"
                          "<lookat origin=\"0,0,0\" target=\"0,2,0\" up=\"0,1,0\"/>\n"
                          "</transform></sensor>"));
    EXPECT_EQ(parallel.message(), "<lookat> up is parallel to the view");
    EXPECT_EQ(parallel.where(), "<string>:3");
    EXPECT_EQ(
        parse_error(scene("<shape type=\"a\"><transform name=\"t\"><lookat "
                          "origin=\"1,1,1\" target=\"1,1,1\"/></transform></shape>"))
            .message(),
        "<lookat> origin and target are the same point");
}

TEST(SceneXml, TransformsComposeInDocumentOrder) {
    // Each operation applies after the ones before it: scale, then rotate, then move.
    Matrix4 srt = to_world(R"(<scale value="2"/><rotate y="1" angle="90"/>
                              <translate x="1"/>)");
    expect_near(apply(srt, {1, 0, 0}), {1, 0, -2});  // (2,0,0) -> (0,0,-2) -> (1,0,-2)
    Matrix4 trs = to_world(R"(<translate x="1"/><rotate y="1" angle="90"/>
                              <scale value="2"/>)");
    expect_near(apply(trs, {1, 0, 0}), {0, 0, -4});  // (2,0,0) -> (0,0,-2) -> (0,0,-4)

    // Right-handed rotation; per-axis defaults (translate 0, scale 1); value= forms.
    expect_near(apply(to_world(R"(<rotate value="0 0 1" angle="90"/>)"), {1, 0, 0}),
                {0, 1, 0});
    expect_near(apply(to_world(R"(<scale x="3"/>)"), {1, 1, 1}), {3, 1, 1});
    expect_near(apply(to_world(R"(<scale value="1, 2, 3"/>)"), {1, 1, 1}), {1, 2, 3});
    expect_near(apply(to_world(R"(<translate value="1, 2, 3"/>)"), {0, 0, 0}), {1, 2, 3});
    expect_near(apply(to_world(R"(<translate z="4"/>)"), {0, 0, 0}), {0, 0, 4});
    EXPECT_EQ(to_world(""), Matrix4::Identity());
}

TEST(SceneXml, MatrixIsRowMajor) {
    Matrix4 m = to_world(R"(<matrix value="1 0 0 5  0 1 0 6  0 0 1 7  0 0 0 1"/>)");
    EXPECT_EQ(m(0, 3), 5);
    EXPECT_EQ(m(2, 3), 7);
    Matrix4 three = to_world(R"(<matrix value="0 -1 0  1 0 0  0 0 1"/>)");
    expect_near(apply(three, {1, 0, 0}), {0, 1, 0});
    EXPECT_EQ(three(3, 3), 1);
    EXPECT_EQ(parse_error(scene("<shape type=\"a\"><transform name=\"t\">"
                                "<matrix value=\"1 2 3\"/></transform></shape>"))
                  .message(),
              "<matrix> needs 16 numbers (or 9), got 3");
}

TEST(SceneXml, DefaultsDefinesAndSubstitution) {
    std::string text = scene(
        "<default name=\"spp\" value=\"4\"/><default name=\"s\" value=\"9\"/>\n"
        "<sampler type=\"independent\"><integer name=\"sample_count\" value=\"$spp\"/>\n"
        "<string name=\"label\" value=\"a$s.$spp\"/></sampler>");
    ObjectPtr sampler = parse(text)->children.at(0);
    EXPECT_EQ(sampler->get_int("sample_count"), 4);
    EXPECT_EQ(sampler->get_string("label"), "a9.4");  // the longest name wins: not "9pp"
    EXPECT_EQ(parse(text, {{"spp", "16"}})->children.at(0)->get_int("sample_count"), 16);

    // A define that names no default is still a value.
    ObjectPtr film = parse(scene("<film type=\"hdrfilm\"><integer name=\"width\" "
                                 "value=\"$res\"/></film>"),
                           {{"res", "256"}});
    EXPECT_EQ(film->children.at(0)->get_int("width"), 256);

    Error unknown =
        parse_error(scene("<film type=\"hdrfilm\">\n"
                          "<integer name=\"width\" value=\"$res\"/></film>"));
    EXPECT_EQ(unknown.message(), "undefined parameter '$res'");
    EXPECT_EQ(unknown.where(), "<string>:3");
    // A default applies from where it is written on.
    EXPECT_EQ(parse_error(scene("<film type=\"$t\"/><default name=\"t\" value=\"x\"/>"))
                  .message(),
              "undefined parameter '$t'");
}

TEST(SceneXml, IncludesResolveRelativeToTheIncludingFile) {
    TempDir dir("scene_xml_include");
    std::filesystem::create_directories(dir.path() / "parts");
    dir.write("parts/materials.xml",
              "<scene version=\"3.0.0\">\n"
              "  <bsdf type=\"diffuse\" id=\"mat\"/>\n"
              "  <include filename=\"shape.xml\"/>\n"
              "</scene>\n");
    dir.write("parts/shape.xml",
              "<shape type=\"obj\"><string name=\"filename\" value=\"mesh.obj\"/>\n"
              "<string name=\"texture\" value=\"tex.png\"/></shape>\n");
    dir.write("main.xml", scene("<include filename=\"parts/materials.xml\"/>\n"
                                "<shape type=\"sphere\"><ref id=\"mat\"/></shape>"));
    ObjectPtr s = parse_scene_file(dir.path() / "main.xml");
    ASSERT_EQ(s->children.size(), 3u);
    const SceneObject& bsdf = *s->children[0];
    EXPECT_EQ(bsdf.type, "diffuse");
    EXPECT_EQ(bsdf.where.str(), (dir.path() / "parts/materials.xml").string() + ":2");
    const SceneObject& mesh = *s->children[1];
    EXPECT_EQ(mesh.get_string("filename"), (dir.path() / "parts/mesh.obj").string());
    EXPECT_EQ(mesh.get_string("texture"), "tex.png");  // only filename is a path
    EXPECT_EQ(s->children[2]->children.at(0), s->children[0]);

    // Mitsuba resolves against the main scene's directory: used when only that exists.
    dir.write("mesh.obj", "");
    ObjectPtr again = parse_scene_file(dir.path() / "main.xml");
    EXPECT_EQ(again->children[1]->get_string("filename"),
              (dir.path() / "mesh.obj").string());
}

// fuzz_scene_xml's find: a filename in an included file too long for the file system
// to look up (ENAMETOOLONG) made the Mitsuba-style lookup throw std::filesystem's error,
// which ended the program. Such a name resolves beside its file, for its reader to
// reject.
TEST(SceneXml, AFilenameTooLongToLookUpResolvesLocally) {
    TempDir dir("scene_xml_long_name");
    const std::string name(4000, 'n');
    dir.write("shape.xml", "<shape type=\"obj\"><string name=\"filename\" value=\"" + name
                               + "\"/></shape>\n");
    dir.write("main.xml", scene("<include filename=\"shape.xml\"/>"));
    ObjectPtr s = parse_scene_file(dir.path() / "main.xml");
    ASSERT_EQ(s->children.size(), 1u);
    EXPECT_EQ(s->children[0]->get_string("filename"), (dir.path() / name).string());
}

TEST(SceneXml, IncludeCycleIsAnError) {
    TempDir dir("scene_xml_cycle");
    std::filesystem::path loop =
        dir.write("loop.xml",
                  "<scene version=\"3.0.0\">\n<include filename=\"loop.xml\"/>\n"
                  "</scene>\n");
    Error e = error_of([&] { parse_scene_file(loop); });
    EXPECT_EQ(e.message(), "includes nested deeper than 16 levels (an include cycle?)");
    EXPECT_EQ(e.where(), loop.string() + ":2");
}

TEST(SceneXml, ErrorsInAnIncludedFileNameThatFile) {
    TempDir dir("scene_xml_include_error");
    std::filesystem::path bad = dir.write(
        "bad.xml",
        "<bsdf type=\"diffuse\">\n\n<float name=\"alpha\" value=\"x1\"/></bsdf>");
    dir.write("main.xml", scene("<include filename=\"bad.xml\"/>"));
    Error e = error_of([&] { parse_scene_file(dir.path() / "main.xml"); });
    EXPECT_EQ(e.message(), "'x1' is not a number");
    EXPECT_EQ(e.where(), bad.string() + ":3");
    Error missing = parse_error(scene("<include filename=\"nowhere.xml\"/>"));
    EXPECT_EQ(missing.message(), "cannot read the included file '/scenes/nowhere.xml'");
    EXPECT_EQ(missing.where(), "<string>:2");
}

TEST(SceneXml, RefsResolveToEarlierObjects) {
    ObjectPtr s =
        parse(scene("<texture type=\"bitmap\" id=\"wood\"/>\n"
                    "<bsdf type=\"diffuse\" id=\"d\">\n"
                    "  <ref name=\"reflectance\" id=\"wood\"/></bsdf>\n"
                    "<shape type=\"sphere\"><ref id=\"d\"/></shape>"));
    ObjectPtr wood = s->children.at(0), diffuse = s->children.at(1);
    EXPECT_EQ(s->children.at(2)->children.at(0), diffuse);
    ObjectPtr reflectance = diffuse->find_child("reflectance");
    ASSERT_TRUE(reflectance);
    EXPECT_EQ(reflectance->type, "bitmap");
    EXPECT_EQ(reflectance->id, "wood");
    EXPECT_EQ(wood->name, "");  // the declaration keeps its own (empty) name

    Error unknown =
        parse_error(scene("<shape type=\"sphere\">\n<ref id=\"nope\"/></shape>"));
    EXPECT_EQ(unknown.message(),
              "unknown id 'nope' (a <ref> must follow the object it names)");
    EXPECT_EQ(unknown.where(), "<string>:3");
    EXPECT_EQ(parse_error(scene("<shape type=\"a\"><ref id=\"b\"/></shape>\n"
                                "<bsdf type=\"x\" id=\"b\"/>"))
                  .where(),
              "<string>:2");  // forward refs are not supported
    Error duplicate =
        parse_error(scene("<bsdf type=\"x\" id=\"b\"/>\n"
                          "<shape type=\"a\"><bsdf type=\"y\" id=\"b\"/></shape>"));
    EXPECT_EQ(duplicate.message(), "duplicate id 'b' (first defined at <string>:2)");
    EXPECT_EQ(duplicate.where(), "<string>:3");
}

struct ErrorCase {
    std::string text, message;
    int line;
};

TEST(SceneXml, ErrorsCarryTheLine) {
    const std::string Head = "<scene version=\"3.0.0\">\n<shape type=\"obj\">\n";
    const std::vector<ErrorCase> cases = {
        {Head + "\n<foo/></shape></scene>", "unknown tag <foo>", 4},
        {Head + "<float name=\"r\" value=\"abc\"/></shape></scene>",
         "'abc' is not a number", 3},
        {Head + "<bsdf type=\"a\">\n</shape></scene>",
         "malformed XML: Start-end tags mismatch", 4},
        {Head + "<float name=\"r\" value=\"1\"",
         "malformed XML: Error parsing start element tag", 3},
        {"<shape type=\"obj\"/>", "the root element must be <scene>, not <shape>", 1},
        {"<scene>\n</scene>", "missing attribute 'version' in <scene>", 1},
        {"<scene version=\"0.5.0\"/>",
         "scene version 0.5.0 is not supported (Loom reads Mitsuba 2 and 3 scenes)", 1},
        {"<scene version=\"3.0\"/>", "'3.0' is not a version (major.minor.patch)", 1},
        {Head + "<bsdf/></shape></scene>", "missing attribute 'type' in <bsdf>", 3},
        {Head + "<float name=\"r\" value=\"1\" unit=\"cm\"/></shape></scene>",
         "unexpected attribute 'unit' in <float>", 3},
        {Head + "<translate x=\"1\"/></shape></scene>",
         "<translate> may only appear inside <transform>", 3},
        {Head + "<transform name=\"t\">\n<bsdf type=\"a\"/></transform></shape></scene>",
         "<transform> may only contain translate, rotate, scale, matrix and lookat, not "
         "<bsdf>",
         4},
        {Head
             + "<float name=\"r\" value=\"1\"><float name=\"s\" value=\"2\"/></float>"
               "</shape></scene>",
         "<float> cannot have contents", 3},
        {Head + "hello</shape></scene>", "unexpected text 'hello'", 3},
        {Head + "<integer name=\"n\" value=\"1.5\"/></shape></scene>",
         "'1.5' is not an integer", 3},
        {Head + "<integer name=\"n\" value=\"99999999999999999999\"/></shape></scene>",
         "'99999999999999999999' is out of range", 3},
        {Head + "<boolean name=\"b\" value=\"yes\"/></shape></scene>",
         "'yes' is not a boolean (true or false)", 3},
        {Head + "<rgb name=\"c\" value=\"1 2\"/></shape></scene>",
         "<rgb> needs 1 or 3 numbers, got 2", 3},
        {Head + "<spectrum name=\"c\" value=\"400:0.1, 700:0.2\"/></shape></scene>",
         "spectral values are not supported; use rgb", 3},
        {Head + "<spectrum name=\"c\" filename=\"d65.spd\"/></shape></scene>",
         "spectral values are not supported; use rgb", 3},
        {Head + "<point name=\"p\" value=\"1 2 3\" x=\"1\"/></shape></scene>",
         "<point> takes value= or x=, y=, z=, not both", 3},
        {Head
             + "<float name=\"r\" value=\"1\"/>\n<float name=\"r\" value=\"2\"/>"
               "</shape></scene>",
         "duplicate property 'r' (first at <string>:3)", 4},
        {Head + "<scene version=\"3.0.0\"/></shape></scene>",
         "<scene> may only be the root element", 3},
        {Head + "<transform name=\"t\"><rotate x=\"1\"/></transform></shape></scene>",
         "missing attribute 'angle' in <rotate>", 3},
    };
    for (const ErrorCase& c : cases) {
        Error e = parse_error(c.text);
        EXPECT_EQ(e.message(), c.message) << c.text;
        EXPECT_EQ(e.where(), "<string>:" + std::to_string(c.line)) << c.text;
    }
}

/// \p n objects nested in each other: `<bsdf type="twosided">` around ... around one.
std::string nested_bsdfs(int n) {
    std::string text;
    for (int i = 0; i < n; ++i) text += "<bsdf type=\"twosided\">";
    for (int i = 0; i < n; ++i) text += "</bsdf>";
    return text;
}

TEST(SceneXml, DeepNestingIsAnErrorNotAStackOverflow) {
    // 100 levels (the scene's contents are level 1) still parse.
    ObjectPtr deep =
        parse(scene("<shape type=\"sphere\">" + nested_bsdfs(99) + "</shape>"));
    const SceneObject* object = deep.get();
    int levels = 0;
    for (; !object->children.empty(); ++levels) object = object->children[0].get();
    EXPECT_EQ(levels, 100);

    for (int n : {100, 100'000}) {
        Error e = parse_error(
            scene("<shape type=\"sphere\">\n" + nested_bsdfs(n) + "</shape>"));
        EXPECT_EQ(e.message(), "nesting deeper than 100 levels") << n;
        EXPECT_EQ(e.where(), "<string>:3") << n;
    }
}

TEST(SceneXml, RefsCountTowardsTheNestingDepth) {
    // Each level refers to the one before: 60 objects in the text, 60 levels in the
    // tree, and a ref to the last inside 41 more levels would make 101.
    std::string text = "<bsdf type=\"diffuse\" id=\"b0\"/>\n";
    for (int i = 1; i < 60; ++i)
        text += fmt::format(
            "<bsdf type=\"twosided\" id=\"b{}\"><ref id=\"b{}\"/></bsdf>\n", i, i - 1);
    auto ref_inside = [&](int levels) {
        std::string open, close;
        for (int i = 0; i < levels; ++i)
            open += "<bsdf type=\"twosided\">", close += "</bsdf>";
        return scene(text + open + "\n<ref id=\"b59\"/>" + close);
    };
    EXPECT_NO_THROW(parse(ref_inside(40)));
    Error e = parse_error(ref_inside(41));
    EXPECT_EQ(e.message(), "nesting deeper than 100 levels");
    EXPECT_EQ(e.where(), "<string>:63");
}

TEST(SceneXml, NumbersBeyondTheMagnitudeBoundAreErrors) {
    const std::string Head = "<scene version=\"3.0.0\">\n<shape type=\"obj\">\n";
    const std::string Bound = " is out of range: expected a number in [-1e+15, 1e+15]";
    const std::vector<ErrorCase> cases = {
        {Head
             + "<transform name=\"to_world\"><scale value=\"-1e18\"/></transform>"
               "</shape></scene>",
         "'-1e18'" + Bound, 3},
        {Head
             + "<transform name=\"to_world\">\n<lookat origin=\"1e20,0,0\" "
               "target=\"0,0,0\"/></transform></shape></scene>",
         "'1e20'" + Bound, 4},
        {Head
             + "<transform name=\"t\"><translate x=\"2e15\"/></transform></shape>"
               "</scene>",
         "'2e15'" + Bound, 3},
        {Head
             + "<transform name=\"t\"><matrix value=\"1 0 0 0 0 1 0 0 0 0 1 0 0 0 "
               "-1e300 1\"/></transform></shape></scene>",
         "'-1e300'" + Bound, 3},
        {Head + "<point name=\"p\" value=\"0, 1e16, 0\"/></shape></scene>",
         "'1e16'" + Bound, 3},
        {Head + "<float name=\"radius\" value=\"1e30\"/></shape></scene>",
         "'1e30'" + Bound, 3},
    };
    for (const ErrorCase& c : cases) {
        Error e = parse_error(c.text);
        EXPECT_EQ(e.message(), c.message) << c.text;
        EXPECT_EQ(e.where(), "<string>:" + std::to_string(c.line)) << c.text;
    }
    // The bound itself is accepted.
    EXPECT_EQ(to_world("<translate x=\"1e15\"/>")(0, 3), 1e15);
}

TEST(SceneXml, UnexpectedTextShowsItsFirstLineOnly) {
    Error e =
        parse_error(scene("<shape type=\"obj\">\n\n  first line\nsecond line\n</shape>"));
    EXPECT_EQ(e.message(), "unexpected text 'first line...'");
    EXPECT_EQ(e.where(), "<string>:4");
    Error longer =
        parse_error(scene("<shape type=\"obj\">" + std::string(50, 'x') + "</shape>"));
    EXPECT_EQ(longer.message(), "unexpected text '" + std::string(40, 'x') + "...'");
}

TEST(SceneXml, ADefineTheSceneDoesNotUseIsAnError) {
    TempDir dir("scene_xml_unused_define");
    const std::filesystem::path path = dir.write(
        "scene.xml", scene("<default name=\"spp\" value=\"4\"/>\n"
                           "<sampler type=\"independent\"><integer name=\"sample_count\" "
                           "value=\"$res\"/></sampler>"));
    // A define that replaces a $name, or overrides a <default> (used or not), is fine.
    EXPECT_NO_THROW(parse_scene_file(path, {{"res", "8"}, {"spp", "16"}}));
    Error e = error_of([&] { parse_scene_file(path, {{"res", "8"}, {"nosuch", "3"}}); });
    EXPECT_EQ(e.message(), "-D nosuch is not used by the scene");
    EXPECT_EQ(e.where(), path.string());
}

TEST(SceneXml, AFileThatOpensButCannotBeReadIsAnError) {
    for (const char* path : {"/proc/self/mem", "/"}) {
        Error e = error_of([&] { parse_scene_file(path); });
        EXPECT_EQ(e.message(), "cannot read the scene file") << path;
        EXPECT_EQ(e.where(), path);
    }
}

TEST(SceneXml, PointsAndVectors) {
    ObjectPtr s =
        parse(scene("<emitter type=\"point\"><point name=\"a\" x=\"1\" z=\"3\"/>"
                    "<vector name=\"b\" value=\"1, 2, 3\"/>"
                    "<point name=\"c\" value=\"2\"/></emitter>"));
    const SceneObject& e = *s->children.at(0);
    EXPECT_EQ(e.get_point("a"), Point3<double>(1, 0, 3));
    EXPECT_TRUE(std::holds_alternative<Vec3<double>>(e.find("b")->value));
    EXPECT_EQ(e.get_vector("b"), Vec3<double>(1, 2, 3));
    EXPECT_EQ(e.get_point("b"), Point3<double>(1, 2, 3));  // Mitsuba stores both alike
    EXPECT_EQ(e.get_point("c"), Point3<double>(2, 2, 2));
}

TEST(SceneXml, TypedGettersCheckTheType) {
    ObjectPtr s =
        parse(scene("<bsdf type=\"x\">\n<string name=\"alpha\" value=\"0.1\"/>\n"
                    "<integer name=\"n\" value=\"3\"/>\n"
                    "<integer name=\"big\" value=\"5000000000\"/>\n"
                    "<float name=\"grey\" value=\"0.25\"/>\n"
                    "<boolean name=\"flag\" value=\"TRUE\"/></bsdf>"));
    const SceneObject& b = *s->children.at(0);
    Error wrong = error_of([&] { b.get_float("alpha"); });
    EXPECT_EQ(wrong.message(),
              "property 'alpha' of bsdf 'x' is a string, expected a float");
    EXPECT_EQ(wrong.where(), "<string>:3");
    EXPECT_EQ(b.get_float("n"), 3);  // an integer is a float
    EXPECT_EQ(error_of([&] { b.get_int("grey"); }).message(),
              "property 'grey' of bsdf 'x' is a float, expected an integer");
    EXPECT_EQ(error_of([&] { b.get_int("big"); }).message(),
              "integer 'big' of bsdf 'x' is out of range: 5000000000");
    EXPECT_EQ(b.get_rgb("grey"), RGB(Float(0.25)));
    EXPECT_TRUE(b.get_bool("flag"));
    EXPECT_EQ(b.get_float("missing", 7.5), 7.5);
    EXPECT_EQ(b.find("missing"), nullptr);
    Error missing = error_of([&] { b.get_rgb("reflectance"); });
    EXPECT_EQ(missing.message(), "missing property 'reflectance' of bsdf 'x'");
    EXPECT_EQ(missing.where(), "<string>:2");
}

TEST(SceneXml, CheckAllUsedReportsWhatNobodyRead) {
    ObjectPtr s =
        parse(scene("<bsdf type=\"diffuse\" id=\"d\">\n"
                    "<float name=\"alpha\" value=\"1\"/>\n"
                    "<rgb name=\"foo\" value=\"1\"/></bsdf>\n"
                    "<shape type=\"obj\">\n<emitter type=\"area\"/></shape>"));
    const SceneObject& bsdf = *s->children.at(0);
    bsdf.get_float("alpha");
    Error e = error_of([&] { bsdf.check_all_used(); });
    EXPECT_EQ(e.message(), "unsupported property 'foo' of bsdf 'diffuse'");
    EXPECT_EQ(e.where(), "<string>:4");
    ASSERT_NE(bsdf.find("foo"), nullptr);
    EXPECT_NO_THROW(bsdf.check_all_used());

    const SceneObject& shape = *s->children.at(1);
    Error child = error_of([&] { shape.check_all_used(); });
    EXPECT_EQ(child.message(), "unsupported emitter 'area' inside shape 'obj'");
    EXPECT_EQ(child.where(), "<string>:6");
    EXPECT_EQ(shape.children_of("emitter").size(), 1u);
    EXPECT_NO_THROW(shape.check_all_used());

    // The scene's declarations with an id need no reader; its other objects do.
    Error top = error_of([&] { s->check_all_used(); });
    EXPECT_EQ(top.message(), "unsupported shape 'obj' inside scene");
    s->children_of("shape");
    EXPECT_NO_THROW(s->check_all_used());
}

// ---- write_scene_xml

/// \p v as text that tells any two different values apart: the alternative, then numbers
/// as hex floats (exact; -0 is not 0).
std::string exact(const Property::Value& v) {
    struct Visitor {
        std::string operator()(double x) const { return fmt::format("{:a}", x); }
        std::string operator()(long long x) const { return fmt::format("{}", x); }
        std::string operator()(bool x) const { return x ? "true" : "false"; }
        std::string operator()(const std::string& x) const { return x; }
        std::string operator()(const RGB& c) const {
            return fmt::format("{:a} {:a} {:a}", c[0], c[1], c[2]);
        }
        std::string operator()(const Point3<double>& p) const {
            return fmt::format("{:a} {:a} {:a}", p.x, p.y, p.z);
        }
        std::string operator()(const Vec3<double>& d) const {
            return fmt::format("{:a} {:a} {:a}", d.x, d.y, d.z);
        }
        std::string operator()(const Matrix4& m) const {
            std::string text;
            for (int i = 0; i < 16; ++i) text += fmt::format("{:a} ", m(i / 4, i % 4));
            return text;
        }
    };
    return fmt::format("{}: {}", v.index(), std::visit(Visitor{}, v));
}

/// Which object of the second tree each object of the first one is, and back.
struct Correspondence {
    std::map<const SceneObject*, const SceneObject*> forth, back;
};

/// Expects \p b to be \p a again: the same categories, types, names, ids (where \p a has
/// one), properties with bit-identical values, and children in the same order, an object
/// that appears twice in one tree being one object in the other too. \p path names the
/// object in failures.
void expect_same(const SceneObject& a, const SceneObject& b, const std::string& path,
                 Correspondence& seen) {
    EXPECT_EQ(b.category, a.category) << path;
    EXPECT_EQ(b.type, a.type) << path;
    if (!a.id.empty()) {
        EXPECT_EQ(b.id, a.id) << path;
    }
    EXPECT_EQ(b.name, a.name) << path;
    ASSERT_EQ(b.properties.size(), a.properties.size()) << path;
    for (std::size_t i = 0; i < a.properties.size(); ++i) {
        EXPECT_EQ(b.properties[i].name, a.properties[i].name) << path;
        EXPECT_EQ(exact(b.properties[i].value), exact(a.properties[i].value))
            << path << " " << a.properties[i].name;
    }
    ASSERT_EQ(b.children.size(), a.children.size()) << path;
    for (std::size_t i = 0; i < a.children.size(); ++i) {
        const SceneObject* child_a = a.children[i].get();
        const SceneObject* child_b = b.children[i].get();
        std::string child_path = fmt::format("{}/{}[{}]", path, child_a->category, i);
        auto [forth, new_a] = seen.forth.emplace(child_a, child_b);
        auto [back, new_b] = seen.back.emplace(child_b, child_a);
        EXPECT_EQ(forth->second, child_b) << child_path << " is shared in the first only";
        EXPECT_EQ(back->second, child_a) << child_path << " is shared in the second only";
        if (new_a && new_b) expect_same(*child_a, *child_b, child_path, seen);
    }
}

void expect_same(const SceneObject& a, const SceneObject& b) {
    Correspondence seen;
    expect_same(a, b, "scene", seen);
}

std::size_t count(const std::string& text, const std::string& part) {
    std::size_t n = 0;
    for (auto at = text.find(part); at != std::string::npos; at = text.find(part, at + 1))
        ++n;
    return n;
}

/// A scene of two files with defaults, a define, a bsdf shared by two shapes, a named
/// ref and a string that needs escaping.
ObjectPtr included_scene(const TempDir& dir) {
    std::filesystem::create_directories(dir.path() / "parts");
    dir.write("parts/materials.xml",
              "<scene version=\"3.0.0\">\n"
              "  <default name=\"tint\" value=\"0.1\"/>\n"
              "  <texture type=\"bitmap\" id=\"wood\">\n"
              "    <string name=\"filename\" value=\"wood.exr\"/></texture>\n"
              "  <bsdf type=\"diffuse\" id=\"mat\"><ref name=\"reflectance\" "
              "id=\"wood\"/></bsdf>\n"
              "</scene>\n");
    std::filesystem::path main = dir.write(
        "main.xml",
        scene(
            "<default name=\"albedo\" value=\"0.5\"/>\n"
            "<include filename=\"parts/materials.xml\"/>\n"
            "<bsdf type=\"plastic\" id=\"coat\">\n"
            "  <rgb name=\"diffuse_reflectance\" value=\"$albedo, $tint, 0.3\"/>\n"
            "  <string name=\"note\" value=\"a &amp; b &lt; &quot;c&quot;&#10;d\"/>\n"
            "</bsdf>\n"
            "<shape type=\"sphere\"><float name=\"radius\" value=\"$r\"/>"
            "<ref id=\"mat\"/></shape>\n"
            "<shape type=\"obj\" name=\"mesh\"><string name=\"filename\" "
            "value=\"m.obj\"/>\n"
            "  <boolean name=\"face_normals\" value=\"true\"/>"
            "<vector name=\"dir\" value=\"0.1, -2, 1e-30\"/><ref id=\"mat\"/></shape>"));
    return parse_scene_file(main, {{"albedo", "0.25"}, {"r", "0.7"}});
}

TEST(SceneXmlWrite, TheFormatsSceneRoundTrips) {
    TempDir dir("scene_xml_write_formats");
    ObjectPtr s = parse_scene_file(dir.write("scene.xml", FormatsScene));
    std::string text = write_scene_xml(*s);
    EXPECT_TRUE(text.starts_with("<scene version=\"3.0.0\">\n")) << text;
    EXPECT_EQ(text.find('$'), std::string::npos) << text;
    EXPECT_EQ(text.find("<default"), std::string::npos) << text;
    EXPECT_EQ(count(text, "type=\"hair\""), 1u) << text;  // written once
    EXPECT_EQ(count(text, "<ref id=\"thread\"/>"), 2u) << text;
    ObjectPtr again = parse(text);
    expect_same(*s, *again);
    EXPECT_EQ(again->children.at(4)->children.at(0), again->children.at(3));
    EXPECT_EQ(again->children.at(5)->children.at(0), again->children.at(3));
}

TEST(SceneXmlWrite, IncludesDefinesAndASharedRefRoundTrip) {
    TempDir dir("scene_xml_write_include");
    ObjectPtr s = included_scene(dir);
    ASSERT_EQ(s->children.size(), 5u);
    std::string text = write_scene_xml(*s);
    for (const char* resolved : {"$", "<default", "<include"})
        EXPECT_EQ(text.find(resolved), std::string::npos) << resolved << " in " << text;
    EXPECT_EQ(count(text, "<ref id=\"mat\"/>"), 2u) << text;
    EXPECT_EQ(count(text, "<ref name=\"reflectance\" id=\"wood\"/>"), 1u) << text;
    ObjectPtr again = parse(text);
    expect_same(*s, *again);
    EXPECT_EQ(again->children.at(2)->get_rgb("diffuse_reflectance"),
              RGB(Float(0.25), Float(0.1), Float(0.3)));
    EXPECT_EQ(again->children.at(2)->get_string("note"), "a & b < \"c\"\nd");
    EXPECT_EQ(again->children.at(3)->children.at(0), again->children.at(1));
    EXPECT_EQ(again->children.at(4)->children.at(0), again->children.at(1));
    EXPECT_EQ(again->children.at(1)->find_child("reflectance")->get_string("filename"),
              (dir.path() / "parts/wood.exr").string());
}

TEST(SceneXmlWrite, AComposedTransformComesBackBitExact) {
    // Irrational entries that need all 17 digits, and a product whose first row is
    // (-1, -0, 0, -2): multiplied by the identity, the -0 would become 0.
    for (const char* ops :
         {"<scale value=\"0.3, 2, 1.7\"/><rotate value=\"1, 2, 3\" angle=\"31\"/>"
          "<lookat origin=\"1, 2.5, -4\" target=\"0.1, 0, 0.3\" up=\"0, 1, 0\"/>",
          "<matrix value=\"1 0 0 0  0 -1 0 0  0 -1 1 0  0 0 0 1\"/>"
          "<matrix value=\"-1 0 0 -2  0 1 0 0  0 0 1 0  0 0 0 1\"/>"}) {
        ObjectPtr s = parse(scene("<shape type=\"sphere\"><transform name=\"to_world\">"
                                  + std::string(ops) + "</transform></shape>"));
        std::string text = write_scene_xml(*s);
        EXPECT_EQ(count(text, "<matrix value="), 1u) << text;
        Matrix4 m = s->children.at(0)->get_transform("to_world");
        Matrix4 back = parse(text)->children.at(0)->get_transform("to_world");
        for (int i = 0; i < 16; ++i)
            EXPECT_EQ(fmt::format("{:a}", back(i / 4, i % 4)),
                      fmt::format("{:a}", m(i / 4, i % 4)))
                << ops << ": entry " << i;
    }
}

TEST(SceneXmlWrite, WritingWhatItReadIsStable) {
    TempDir dir("scene_xml_write_stable");
    for (ObjectPtr s :
         {parse_scene_file(dir.write("scene.xml", FormatsScene)), included_scene(dir)}) {
        std::string text = write_scene_xml(*s);
        EXPECT_EQ(write_scene_xml(*parse(text)), text);
    }
}

TEST(SceneXmlWrite, ASharedObjectWithoutAnIdGetsANewOne) {
    auto object = [](const char* category, const char* type, std::string id = "") {
        auto o = std::make_shared<SceneObject>();
        o->category = category;
        o->type = type;
        o->id = std::move(id);
        return o;
    };
    auto root = object("scene", "scene");
    auto shared = object("bsdf", "diffuse");
    auto taken = object("bsdf", "conductor", "bsdf_1");  // the first new id is in use
    auto first = object("shape", "sphere"), second = object("shape", "sphere");
    first->children = {shared};
    second->children = {shared};
    root->children = {taken, first, second};
    std::string text = write_scene_xml(*root);
    EXPECT_EQ(count(text, "<bsdf type=\"diffuse\" id=\"bsdf_2\"/>"), 1u) << text;
    EXPECT_EQ(count(text, "<ref id=\"bsdf_2\"/>"), 1u) << text;
    ObjectPtr again = parse(text);
    expect_same(*root, *again);
    EXPECT_EQ(again->children.at(2)->children.at(0),
              again->children.at(1)->children.at(0));
}

TEST(SceneXmlWrite, WhatTheXmlCannotSayIsAnError) {
    // A define's value is not substituted again: a '$' can reach the tree.
    ObjectPtr dollar =
        parse(scene("<bsdf type=\"x\">\n<string name=\"price\" value=\"$cost\"/></bsdf>"),
              {{"cost", "$5"}});
    Error e = error_of([&] { write_scene_xml(*dollar); });
    EXPECT_EQ(e.message(),
              "cannot write '$5': Mitsuba XML has no way to write a '$' in a value");
    EXPECT_EQ(e.where(), "<string>:3");

    auto root = std::make_shared<SceneObject>();
    root->category = root->type = "scene";
    for (const char* type : {"diffuse", "conductor"}) {
        auto bsdf = std::make_shared<SceneObject>();
        bsdf->category = "bsdf";
        bsdf->type = type;
        bsdf->id = "m";
        bsdf->where = {"a.xml", int(root->children.size()) + 1};
        root->children.push_back(bsdf);
    }
    Error twice = error_of([&] { write_scene_xml(*root); });
    EXPECT_EQ(twice.message(),
              "two different objects have the id 'm' (the first at a.xml:1)");
    EXPECT_EQ(twice.where(), "a.xml:2");
}

}  // namespace
}  // namespace loom::io
