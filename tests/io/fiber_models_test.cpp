// The io half of the fiber-model registry (fiber_models.h): every model of fiber::Bcsdf
// has an entry that the scene builder finds by the model's name, and each entry's
// writers read back through its plugin and reader to the parameters they wrote.

#include <map>
#include <string>
#include <variant>

#include <gtest/gtest.h>

#include <loom/core/error.h>
#include <loom/io/fiber_models.h>
#include <loom/io/schemas/fiber_json.h>

#include "support/temp_dir.h"

namespace loom::io {

namespace {

using ChiangIo = FiberModelIo<fiber::ChiangBcsdf<Float, 3>>;
using ThreadIo = FiberModelIo<fiber::ThreadBcsdf<Float, 3>>;
using test::TempDir;

/// The bsdf with id \p id of a scene that holds \p bsdfs, parsed in \p dir.
std::shared_ptr<const SceneObject> parsed_bsdf(const std::string& bsdfs,
                                               const std::filesystem::path& dir,
                                               const std::string& id) {
    const auto root =
        parse_scene_string("<scene version=\"3.0.0\">\n" + bsdfs + "</scene>\n", dir);
    for (const auto& bsdf : root->children_of("bsdf"))
        if (bsdf->id == id) return bsdf;
    ADD_FAILURE() << "no bsdf '" << id << "' in\n" << bsdfs;
    return nullptr;
}

/// The model of the fiber material \p m, which must be an M.
template <typename M>
M model_of(const render::Material& m) {
    const auto* fiber = std::get_if<render::FiberMaterial>(&m);
    if (!fiber || !std::holds_alternative<M>(fiber->model))
        throw Error("not the expected fiber model", "test");
    return std::get<M>(fiber->model);
}

fiber::ChiangParams<Float, 3> chiang() {
    fiber::ChiangParams<Float, 3> p;
    p.eta = 1.5f;
    p.sigma_a = RGB(0.25f, 0.1f, 1.75f);
    p.beta_m = 0.2f;
    p.beta_n = 0.45f;
    p.alpha = -3.5f;
    return p;
}

fiber::ThreadParams<double, 3> eq5_thread() {
    fiber::ThreadParams<double, 3> t;
    t.eta = 1.46;
    t.sigma_a = Spectrum<double, 3>(0.3, 0.2, 0.1);
    t.beta_m = {0.21, 0.32, 0.43};
    t.beta_n = {0.15, 0.5, 0.12};
    t.tilt = 2.5;
    t.scale.form = fiber::ScaleForm::Eq5;
    t.scale.r0a = -0.1, t.scale.r0b = 0.05, t.scale.r0c = 0.2, t.scale.r1a = 0.55;
    t.scale.r2a = 0.7, t.scale.r2b = 4.5, t.scale.r2c = 0.01;
    return t;
}

}  // namespace

TEST(FiberModels, EveryModelOfTheListHasAnEntryFoundByItsName) {
    TempDir dir("fiber_models_cover");
    dir.write("thread.json", ThreadIo::to_json(eq5_thread(), {}).dump());
    // One bsdf per model name; a model missing here fails the test.
    const std::map<std::string, std::string> samples = {
        {"hair", ChiangIo::bsdf_xml(chiang(), "m")},
        {"thread", ThreadIo::bsdf_xml("m", "thread.json")}};
    int covered = 0;
    fiber::for_each_model([&](auto model) {
        using M = typename decltype(model)::type;
        const auto sample = samples.find(std::string(M::name));
        ASSERT_NE(sample, samples.end()) << M::name;
        const auto bsdf = parsed_bsdf(sample->second, dir.path(), "m");
        const std::optional<render::Material> built = build_fiber_bsdf(*bsdf);
        ASSERT_TRUE(built) << M::name;
        EXPECT_NO_THROW(model_of<M>(*built)) << M::name;
        ++covered;
    });
    EXPECT_EQ(covered, int(std::variant_size_v<fiber::Bcsdf>));
    EXPECT_EQ(std::size_t(covered), samples.size());
    const auto diffuse = parsed_bsdf(R"(<bsdf type="diffuse" id="m"/>)", dir.path(), "m");
    EXPECT_FALSE(build_fiber_bsdf(*diffuse));
}

TEST(FiberModels, HairXmlReadsBackToItsParameters) {
    TempDir dir("fiber_models_hair");
    const fiber::ChiangParams<Float, 3> p = chiang();
    const auto bsdf = parsed_bsdf(ChiangIo::bsdf_xml(p, "warp"), dir.path(), "warp");
    const fiber::ChiangParams<Float, 3> q =
        model_of<fiber::ChiangBcsdf<Float, 3>>(ChiangIo::build(*bsdf)).params();
    EXPECT_EQ(q.sigma_a, p.sigma_a);
    EXPECT_EQ(q.beta_m, p.beta_m);
    EXPECT_EQ(q.beta_n, p.beta_n);
    EXPECT_EQ(q.alpha, p.alpha);
    // eta is written as int_ior and read over Mitsuba's default ext_ior, air's 1.000277.
    EXPECT_EQ(q.eta, Float(1.5 / 1.000277));
}

TEST(FiberModels, ThreadXmlAndJsonReadBackToTheirParameters) {
    TempDir dir("fiber_models_thread");
    const fiber::ThreadParams<double, 3> t = eq5_thread();
    const auto file =
        dir.write("cotton.json", ThreadIo::to_json(t, {{"note", 1}}).dump());
    const fiber::ThreadParams<double, 3> read = ThreadIo::read_file(file);
    EXPECT_EQ(fiber::pack(read), fiber::pack(t));
    EXPECT_EQ(read.eta, t.eta);
    EXPECT_EQ(read.scale.form, fiber::ScaleForm::Eq5);

    const auto bsdf =
        parsed_bsdf(ThreadIo::bsdf_xml("yarn", "cotton.json"), dir.path(), "yarn");
    const fiber::ThreadParams<Float, 3> built =
        model_of<fiber::ThreadBcsdf<Float, 3>>(ThreadIo::build(*bsdf)).params();
    EXPECT_EQ(fiber::pack(built), fiber::pack(fiber::cast_params<Float>(t)));
    EXPECT_EQ(built.eta, Float(t.eta));
    EXPECT_EQ(built.tilt, 2.5f);

    // scale_tilt replaces the file's tilt, as Mitsuba's hair takes it (degrees).
    std::string xml = ThreadIo::bsdf_xml("tilted", "cotton.json");
    xml.insert(xml.find("    </bsdf>"),
               "        <float name=\"scale_tilt\" value=\"-4\"/>\n");
    const auto tilted = parsed_bsdf(xml, dir.path(), "tilted");
    using Model = fiber::ThreadBcsdf<Float, 3>;
    EXPECT_EQ(model_of<Model>(ThreadIo::build(*tilted)).params().tilt, -4.0f);
    xml.replace(xml.find("-4"), 2, "46");
    EXPECT_THROW(ThreadIo::build(*parsed_bsdf(xml, dir.path(), "tilted")), Error);
}

// The thread bsdf renders an inverted Chiang fiber's loom.thread/1 file too, with the
// same overrides: sigma_a replaced, the longitudinal roughness times alpha_scale.
TEST(FiberModels, ThreadBsdfRendersAChiangFiberFile) {
    TempDir dir("fiber_models_chiang_file");
    fiber::ChiangParams<double, 3> c;
    c.sigma_a = Spectrum<double, 3>(0.3, 0.6, 0.9);
    c.beta_m = 0.2;
    c.beta_n = 0.35;
    c.alpha = 3;
    dir.write("fiber.json", fiber_to_json(c, {}).dump());
    const auto plain =
        parsed_bsdf(ThreadIo::bsdf_xml("yarn", "fiber.json"), dir.path(), "yarn");
    const fiber::ChiangParams<Float, 3> built =
        model_of<fiber::ChiangBcsdf<Float, 3>>(ThreadIo::build(*plain)).params();
    EXPECT_EQ(fiber::pack(built), fiber::pack(fiber::cast_params<Float>(c)));
    const auto overridden = parsed_bsdf(
        R"(<bsdf type="thread" id="yarn"><string name="filename" value="fiber.json"/>
           <rgb name="sigma_a" value="1, 2, 3"/><float name="alpha_scale" value="2"/>
           </bsdf>)",
        dir.path(), "yarn");
    const fiber::ChiangParams<Float, 3> o =
        model_of<fiber::ChiangBcsdf<Float, 3>>(ThreadIo::build(*overridden)).params();
    EXPECT_EQ(o.sigma_a, RGB(1, 2, 3));
    EXPECT_FLOAT_EQ(o.beta_m, 0.4f);
    EXPECT_FLOAT_EQ(o.beta_n, 0.35f);
}

TEST(FiberModels, ChiangJsonHoldsTheShortestDecimals) {
    fiber::ChiangParams<Float, 3> p;
    p.sigma_a = RGB(0.1f, 0.2f, 0.3f);
    const nlohmann::ordered_json j = ChiangIo::to_json(p);
    EXPECT_EQ(j.dump(),
              R"({"model":"chiang","eta":1.55,"sigma_a":[0.1,0.2,0.3],"beta_m":0.3,)"
              R"("beta_n":0.3,"alpha_deg":2.0})");
}

}  // namespace loom::io
