// loom render: a small scene end to end, -D overrides, outputs and the one-line errors.

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include <loom/io/formats/image_file.h>

#include "support/cli_run.h"

namespace {

using loom::test::CliRun;
using loom::test::expect_one_line_error;

CliRun run(const std::string& args) {
    return loom::test::run_loom(args + " >/dev/null");
}

class RenderCli : public testing::Test {
protected:
    void SetUp() override {
        dir = std::filesystem::temp_directory_path()
              / ("loom_cli_render_" + std::to_string(::getpid()));
        std::filesystem::create_directories(dir);
    }
    void TearDown() override { std::filesystem::remove_all(dir); }
    std::string write(const std::string& name, const std::string& text) const {
        std::ofstream(dir / name) << text;
        return (dir / name).string();
    }
    std::filesystem::path dir;
};

// A diffuse sphere (albedo $albedo) under a uniform sky: its centre pixel shows the
// albedo.
const char* k_sphere_scene = R"(<scene version="3.0.0">
    <default name="albedo" value="0.5"/>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world"><lookat origin="0,0,5" target="0,0,0" up="0,1,0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="16"/></sampler>
        <film type="hdrfilm"><integer name="width" value="16"/><integer name="height" value="12"/>
            <rfilter type="box"/></film>
    </sensor>
    <emitter type="constant"><rgb name="radiance" value="1"/></emitter>
    <shape type="sphere"><float name="radius" value="1"/>
        <bsdf type="diffuse"><rgb name="reflectance" value="$albedo"/></bsdf></shape>
</scene>
)";

TEST_F(RenderCli, RendersAnExrWithAPngPreviewAndHonoursDefines) {
    const std::string scene = write("s.xml", k_sphere_scene);
    const std::string out = (dir / "img.exr").string();
    CliRun r =
        run("render " + scene + " -D albedo=0.25 --spp 512 --seed 2 -q --out " + out);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    ASSERT_TRUE(std::filesystem::exists(dir / "img.png"));
    const loom::render::Image img = loom::io::read_image(out);
    EXPECT_EQ(img.width, 16);
    EXPECT_EQ(img.height, 12);
    EXPECT_NEAR(img(8, 6)[1], 0.25, 0.015);  // the albedo given with -D (4 sigma)
    EXPECT_FLOAT_EQ(img(0, 0)[0], 1.0f);     // the sky
    // Same seed, same image (the threads vary between the two runs).
    const std::string again = (dir / "again.exr").string();
    ASSERT_EQ(run("--threads 1 render " + scene
                  + " -D albedo=0.25 --spp 512 --seed 2 -q "
                    "--no-preview --out "
                  + again)
                  .exit_code,
              0);
    EXPECT_FALSE(std::filesystem::exists(dir / "again.png"));
    EXPECT_EQ(loom::io::read_image(again).pixels, img.pixels);
}

TEST_F(RenderCli, PrintSceneWritesTheResolvedSceneThatRendersTheSame) {
    // The sphere and a triangle from an OBJ, the scene named by a relative path: the
    // printed scene, written elsewhere, must still find the mesh.
    std::string text = k_sphere_scene;
    text.insert(text.find("</scene>"),
                "    <shape type=\"obj\"><string name=\"filename\" value=\"tri.obj\"/>"
                "</shape>\n");
    write("tri.obj", "v 0.5 0.5 1.5\nv 1.5 0.5 1.5\nv 0.5 1.5 1.5\nf 1 2 3\n");
    const std::string scene = std::filesystem::relative(write("s.xml", text)).string();
    std::filesystem::create_directories(dir / "printed");
    const std::string printed = (dir / "printed" / "s.xml").string();
    const std::filesystem::path none = dir / "none.exr";
    CliRun r = run("render " + scene + " -D albedo=0.25 -q --print-scene " + printed
                   + " --out " + none.string());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_FALSE(std::filesystem::exists(none));  // nothing rendered
    std::ifstream in(printed);
    const std::string xml(std::istreambuf_iterator<char>(in), {});
    EXPECT_EQ(xml.find('$'), std::string::npos) << xml;
    EXPECT_EQ(xml.find("<default"), std::string::npos) << xml;
    EXPECT_NE(xml.find("value=\"0.25, 0.25, 0.25\""), std::string::npos) << xml;

    const std::string original = (dir / "original.exr").string();
    const std::string again = (dir / "again.exr").string();
    ASSERT_EQ(
        run("render " + scene + " -D albedo=0.25 --spp 16 --seed 5 -q --out " + original)
            .exit_code,
        0);
    r = run("render " + printed + " --spp 16 --seed 5 -q --out " + again);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(loom::io::read_image(again).pixels, loom::io::read_image(original).pixels);
}

TEST_F(RenderCli, BadScenesGiveOneLineNamingTheirPlace) {
    std::string text = k_sphere_scene;
    text.replace(text.find("type=\"sphere\""), 13, "type=\"torus\"");
    const std::string unknown = write("unknown.xml", text);
    expect_one_line_error(
        run("render " + unknown + " -q --out " + (dir / "x.exr").string()),
        "unknown.xml:11");
    expect_one_line_error(
        run("render " + unknown + " -q --out " + (dir / "x.exr").string()), "torus");
    const std::string scene = write("s.xml", k_sphere_scene);
    expect_one_line_error(
        run("render " + scene + " -q --out " + (dir / "x.bmp").string()), ".bmp");
    expect_one_line_error(run("render " + scene + " -q -D albedo --out x.exr"), "-D");
    expect_one_line_error(
        run("render " + scene + " -q -D albedo=abc --out " + (dir / "x.exr").string()),
        "abc");
    expect_one_line_error(run("render /no/such/scene.xml -q --out x.exr"),
                          "/no/such/scene.xml");
    EXPECT_FALSE(std::filesystem::exists(dir / "x.exr"));
}

}  // namespace
