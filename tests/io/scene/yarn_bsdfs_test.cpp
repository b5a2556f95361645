// Yarns files (io/yarn_bsdfs.h): what yarn_bsdfs_xml writes, read_yarn_bsdfs reads back
// as the same fiber models (eta as int_ior over air, as the scene loader reads it); a
// file without both ids or with a surface bsdf is refused.

#include <variant>

#include <gtest/gtest.h>

#include <loom/core/error.h>
#include <loom/io/scene/yarn_bsdfs.h>
#include <loom/io/schemas/fit_json.h>

#include "support/temp_dir.h"

namespace loom::io {
namespace {

const fiber::Bcsdf& model(const render::Material& m) {
    return std::get<render::FiberMaterial>(m).model;
}

TEST(YarnBsdfs, ChiangFibersRoundTrip) {
    const test::TempDir dir("yarn_bsdfs_chiang");
    fiber::ChiangParams<Float, 3> p;
    p.sigma_a = RGB(0.2f, 0.51f, 1.3f);
    p.beta_m = 0.27f;
    p.beta_n = 0.41f;
    p.alpha = 2.5f;
    p.eta = 1.6f;
    const auto yarns = read_yarn_bsdfs(dir.write("y.xml", yarn_bsdfs_xml(p, "a note")));
    for (const render::Material& m : yarns) {
        const auto& q = std::get<fiber::ChiangBcsdf<Float, 3>>(model(m)).params();
        EXPECT_EQ(q.sigma_a, p.sigma_a);
        EXPECT_EQ(q.beta_m, p.beta_m);
        EXPECT_EQ(q.beta_n, p.beta_n);
        EXPECT_EQ(q.alpha, p.alpha);
        // int_ior is read over Mitsuba's default ext_ior, air's 1.000277.
        EXPECT_NEAR(q.eta, p.eta / 1.000277f, 1e-6f);
    }
}

// A thread file named relative to the yarns file is found beside it.
TEST(YarnBsdfs, ThreadFileBesideTheYarnsFile) {
    const test::TempDir dir("yarn_bsdfs_thread");
    fiber::ThreadParams<double, 3> t;
    t.sigma_a = Spectrum<double, 3>(0.1, 0.2, 0.3);
    dir.write("t.json", thread_to_json(t, {}).dump());
    const auto yarns = read_yarn_bsdfs(dir.write("y.xml", yarn_bsdfs_xml("t.json", "x")));
    const Spectrum<Float, 3> sigma_a(0.1f, 0.2f, 0.3f);
    for (const render::Material& m : yarns) {
        const auto& thread = std::get<fiber::ThreadBcsdf<Float, 3>>(model(m));
        EXPECT_EQ(thread.params().sigma_a, sigma_a);
    }
}

TEST(YarnBsdfs, RefusesMissingIdsAndSurfaces) {
    const test::TempDir dir("yarn_bsdfs_bad");
    EXPECT_THROW(read_yarn_bsdfs(dir.write("one.xml", R"(<scene version="3.0.0">
    <bsdf type="hair" id="warp"/>
</scene>)")),
                 Error);
    EXPECT_THROW(read_yarn_bsdfs(dir.write("surface.xml", R"(<scene version="3.0.0">
    <bsdf type="hair" id="warp"/>
    <bsdf type="diffuse" id="weft"/>
</scene>)")),
                 Error);
}

}  // namespace
}  // namespace loom::io
