// read_curve_file on Mitsuba 3 curve text (round trip with io::mitsuba_curves, blank
// lines, both bases) and read_hair_file on .hair files written here by the layout of
// cemyuksel.com/research/hairmodels (with and without segments and thickness arrays);
// every bad input throws loom::Error naming file:line (text) or the file (binary).

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <loom/core/error.h>
#include <loom/io/formats/curve_file.h>
#include <loom/io/formats/patch_export.h>
#include <loom/yarn/patch_plies.h>

#include "support/temp_dir.h"

namespace loom::io {
namespace {

using render::CurveBasis;
using render::CurveSet;
using test::TempDir;

template <typename F>
std::string error_of(F&& read) {
    try {
        read();
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

// ---------------------------------------------------------------------------------------
// Mitsuba curve text

/// A ply's control points: a wavy line with digits that %.9g has to keep.
yarn::BsplineFit wavy(int n, double offset) {
    yarn::BsplineFit f;
    for (int k = 0; k < n; ++k)
        f.control.push_back({k / 3.0, offset + std::sin(k * 0.7), -offset * k / 7.0});
    return f;
}

TEST(CurveFile, ReadsWhatMitsubaCurvesWrites) {
    std::vector<yarn::PliedYarn> plies(2);
    plies[0].ply_radius = 0.05;
    plies[0].plies = {wavy(6, 0.1), wavy(4, 1.1)};
    plies[1].ply_radius = 1.0 / 3.0;
    plies[1].plies = {wavy(5, -2.5)};
    TempDir dir("curve_round_trip");
    const auto path = dir.write("plies.txt", mitsuba_curves(plies));

    const CurveSet c = read_curve_file(path, CurveBasis::Bspline);
    EXPECT_EQ(c.basis, CurveBasis::Bspline);
    ASSERT_EQ(c.strand_count(), 3u);
    EXPECT_EQ(c.strand_begin, (std::vector<std::uint32_t>{0, 6, 10}));
    EXPECT_EQ(c.strand_end(2), 15u);
    ASSERT_EQ(c.points.size(), 15u);
    ASSERT_EQ(c.radii.size(), 15u);
    std::size_t i = 0;
    for (const yarn::PliedYarn& y : plies)
        for (const yarn::BsplineFit& f : y.plies)
            for (const yarn::Vec3d& p : f.control) {
                EXPECT_FLOAT_EQ(c.points[i].x, float(p.x)) << i;
                EXPECT_FLOAT_EQ(c.points[i].y, float(p.y)) << i;
                EXPECT_FLOAT_EQ(c.points[i].z, float(p.z)) << i;
                EXPECT_FLOAT_EQ(c.radii[i], float(y.ply_radius)) << i;
                ++i;
            }
}

TEST(CurveFile, BlankLinesCrlfTabsAndLinearBasis) {
    TempDir dir("curve_text");
    // Two blank lines and a whitespace-only line between strands, no final newline.
    const auto path = dir.write("lines.txt",
                                "\n-1 0 -1 0.1\r\n1\t0  1 +0.2\r\n\n\n"
                                "0 1 0 0.3\n0 1.5 0 0.25\n  \t \n"
                                "0 2 0 0\n0 3 0 1e-3\n4e0 5 6 0.5");
    const CurveSet c = read_curve_file(path, CurveBasis::Linear);
    EXPECT_EQ(c.basis, CurveBasis::Linear);
    EXPECT_EQ(c.strand_begin, (std::vector<std::uint32_t>{0, 2, 4}));
    ASSERT_EQ(c.points.size(), 7u);
    EXPECT_EQ(c.points[1], Point3<float>(1, 0, 1));
    EXPECT_EQ(c.points[6], Point3<float>(4, 5, 6));
    EXPECT_EQ(c.radii, (std::vector<float>{0.1f, 0.2f, 0.3f, 0.25f, 0, 1e-3f, 0.5f}));
    // The first strand, of 2 points, is too short for a B-spline.
    const std::string e = error_of([&] { read_curve_file(path, CurveBasis::Bspline); });
    EXPECT_NE(e.find(path.string() + ":2"), std::string::npos) << e;
    EXPECT_NE(e.find("has 2 control points; a B-spline curve needs at least 4"),
              std::string::npos)
        << e;
}

TEST(CurveFile, BadTextNamesTheLine) {
    TempDir dir("curve_bad");
    const std::string four = "0 0 0 1\n1 0 0 1\n2 0 0 1\n3 0 0 1\n";
    struct Case {
        std::string text, where, what;
    };
    const std::vector<Case> cases = {
        {four + "\n0 0 0 1\n1 0 0 1\n2 0 0 1\n", ":6", "has 3 control points"},
        {four + "4 0 0\n", ":5", "found 3 values"},
        {four + "4 0 0 1 9\n", ":5", "found 5 values"},
        {"0 0 0 1\n1 0 x 1\n", ":2", "expected a number, found 'x'"},
        {"0 0 0 1\n1 0 0 -0.5\n", ":2", "the radius -0.5 is negative"},
        {"0 nan 0 1\n", ":1", "not a finite float"},
        {"0 0 0 inf\n", ":1", "not a finite float"},
        {"0 0 0 1e40\n", ":1", "not a finite float"},
        {"0 0 3.4e38 1\n", ":1",
         "3.4e38 is out of range: expected a number in [-1e+15, 1e+15]"},
        {"0 0 0 1e16\n", ":1", "1e16 is out of range"},
        {"# a comment\n" + four, ":1", "found 3 values"},
    };
    for (std::size_t k = 0; k < cases.size(); ++k) {
        const auto path = dir.write("bad" + std::to_string(k) + ".txt", cases[k].text);
        const std::string e =
            error_of([&] { read_curve_file(path, CurveBasis::Bspline); });
        EXPECT_NE(e.find(cases[k].what), std::string::npos) << k << ": " << e;
        EXPECT_NE(e.find(path.string() + cases[k].where), std::string::npos)
            << k << ": " << e;
    }
    const auto single = dir.write("single.txt", "0 0 0 1\n\n1 1 1 1\n2 2 2 1\n");
    EXPECT_NE(error_of([&] {
                  read_curve_file(single, CurveBasis::Linear);
              }).find("has 1 control points; a linear curve needs at least 2"),
              std::string::npos);
    const auto empty = dir.write("empty.txt", "\n \n");
    EXPECT_NE(error_of([&] {
                  read_curve_file(empty, CurveBasis::Linear);
              }).find("no control points"),
              std::string::npos);
    EXPECT_NE(error_of([&] {
                  read_curve_file(dir.path() / "none.txt", CurveBasis::Linear);
              }).find("cannot open"),
              std::string::npos);
}

// ---------------------------------------------------------------------------------------
// .hair

/// Appends \p value little-endian.
template <typename T>
void put(std::string& s, T value) {
    auto bytes = std::bit_cast<std::array<char, sizeof(T)>>(value);
    if (std::endian::native == std::endian::big) std::reverse(bytes.begin(), bytes.end());
    s.append(bytes.data(), bytes.size());
}

/// What a test .hair file holds; empty arrays are left out of the file.
struct Hair {
    std::uint32_t strands = 2;
    std::uint32_t default_segments = 0;
    float default_thickness = 0.2f;
    std::vector<std::uint16_t> segments;
    std::vector<float> points;  ///< xyz
    std::vector<float> thickness, transparency, colors;
    std::uint32_t extra_bits = 0;
};

std::string hair_bytes(const Hair& h) {
    std::uint32_t bits = h.extra_bits | (h.segments.empty() ? 0 : 1)
                         | (h.points.empty() ? 0 : 2) | (h.thickness.empty() ? 0 : 4)
                         | (h.transparency.empty() ? 0 : 8) | (h.colors.empty() ? 0 : 16);
    std::string s = "HAIR";
    put(s, h.strands);
    put(s, std::uint32_t(h.points.size() / 3));
    put(s, bits);
    put(s, h.default_segments);
    put(s, h.default_thickness);
    put(s, 0.5f);                               // default transparency
    for (int c = 0; c < 3; ++c) put(s, 0.25f);  // default colour
    s.resize(128, '\0');                        // file information
    for (std::uint16_t n : h.segments) put(s, n);
    for (const std::vector<float>* a :
         {&h.points, &h.thickness, &h.transparency, &h.colors})
        for (float v : *a) put(s, v);
    return s;
}

/// Two strands of 3 and 2 points with every array.
Hair full_hair() {
    Hair h;
    h.segments = {2, 1};
    h.points = {0, 0, 0, 0, 1, 0, 0, 2, 0.5f, 5, 5, 5, 6, 5, 5};
    h.thickness = {0.1f, 0.08f, 0.02f, 0.2f, 0};
    h.transparency = {0, 0, 0, 0, 0};
    h.colors = std::vector<float>(15, 0.75f);
    return h;
}

TEST(HairFile, SegmentsAndThicknessArrays) {
    TempDir dir("hair_full");
    const auto path = dir.write("full.hair", hair_bytes(full_hair()));
    const CurveSet c = read_hair_file(path, 1.0f);  // unused: the file has thickness
    EXPECT_EQ(c.basis, CurveBasis::Linear);
    EXPECT_EQ(c.strand_begin, (std::vector<std::uint32_t>{0, 3}));
    ASSERT_EQ(c.points.size(), 5u);
    EXPECT_EQ(c.points[2], Point3<float>(0, 2, 0.5f));
    EXPECT_EQ(c.points[4], Point3<float>(6, 5, 5));
    EXPECT_EQ(c.radii, (std::vector<float>{0.05f, 0.04f, 0.01f, 0.1f, 0}));
}

TEST(HairFile, DefaultSegmentsAndThickness) {
    Hair h;
    h.strands = 2;
    h.default_segments = 2;
    h.points = {0, 0, 0, 1, 0, 0, 2, 0, 0, 0, 1, 0, 1, 1, 0, 2, 1, 0};
    TempDir dir("hair_default");
    const auto path = dir.write("default.hair", hair_bytes(h));
    const CurveSet c = read_hair_file(path);
    EXPECT_EQ(c.strand_begin, (std::vector<std::uint32_t>{0, 3}));
    ASSERT_EQ(c.points.size(), 6u);
    EXPECT_EQ(c.points[4], Point3<float>(1, 1, 0));
    EXPECT_EQ(c.radii, std::vector<float>(6, 0.1f));  // half the default thickness 0.2
    EXPECT_EQ(read_hair_file(path, 0.03f).radii, std::vector<float>(6, 0.03f));
}

TEST(HairFile, SinglePointStrandsAreDropped) {
    Hair h;
    h.strands = 3;
    h.segments = {0, 1, 0};
    h.points = {9, 9, 9, 0, 0, 0, 0, 0, 1, 8, 8, 8};
    TempDir dir("hair_single");
    const CurveSet c = read_hair_file(dir.write("single.hair", hair_bytes(h)));
    EXPECT_EQ(c.strand_begin, (std::vector<std::uint32_t>{0}));
    ASSERT_EQ(c.points.size(), 2u);
    EXPECT_EQ(c.points[1], Point3<float>(0, 0, 1));
}

TEST(HairFile, BadFilesThrow) {
    TempDir dir("hair_bad");
    auto error = [&](const std::string& name, const std::string& bytes,
                     std::optional<float> radius = std::nullopt) {
        const auto path = dir.write(name, bytes);
        const std::string e = error_of([&] { read_hair_file(path, radius); });
        EXPECT_NE(e.find(path.string() + ")"), std::string::npos) << e;
        return e;
    };
    const std::string good = hair_bytes(full_hair());
    std::string magic = good;
    magic[3] = 'X';
    EXPECT_NE(error("magic.hair", magic).find("not a .hair file"), std::string::npos);
    EXPECT_NE(error("header.hair", good.substr(0, 100)).find("128-byte"),
              std::string::npos);
    EXPECT_NE(error("cut.hair", good.substr(0, good.size() - 4)).find("truncated"),
              std::string::npos);
    EXPECT_NE(error("long.hair", good + "x").find("trailing data"), std::string::npos);

    // Counts far beyond the file are caught by its size, before any allocation.
    Hair huge = full_hair();
    huge.strands = 4000000000u;
    huge.segments.clear();
    huge.default_segments = 60000;
    std::string promising = hair_bytes(huge);
    promising.replace(8, 4, "\xff\xff\xff\xff");  // 2^32 - 1 points
    EXPECT_NE(error("huge.hair", promising).find("truncated"), std::string::npos);
    Hair many_strands = full_hair();
    many_strands.segments.clear();
    many_strands.strands = 4000000000u;
    EXPECT_NE(
        error("strands.hair", hair_bytes(many_strands))
            .find("the strands have 4000000000 points in all but the header says 5"),
        std::string::npos);

    Hair sum = full_hair();
    sum.segments = {2, 2};
    EXPECT_NE(error("sum.hair", hair_bytes(sum)).find("have 6 points in all"),
              std::string::npos);
    Hair no_points = full_hair();
    no_points.points.clear();
    no_points.thickness.clear();
    no_points.transparency.clear();
    no_points.colors.clear();
    EXPECT_NE(error("nopoints.hair", hair_bytes(no_points)).find("no points array"),
              std::string::npos);
    Hair bits = full_hair();
    bits.extra_bits = 64;
    EXPECT_NE(error("bits.hair", hair_bytes(bits)).find("unknown array bits 0x5f"),
              std::string::npos);
    Hair nan = full_hair();
    nan.points[7] = std::numeric_limits<float>::quiet_NaN();
    EXPECT_NE(error("nan.hair", hair_bytes(nan)).find("point 2 is not finite"),
              std::string::npos);
    Hair negative = full_hair();
    negative.thickness[3] = -0.1f;
    EXPECT_NE(error("negative.hair", hair_bytes(negative)).find("of point 3 is negative"),
              std::string::npos);

    Hair plain = full_hair();
    plain.thickness.clear();
    plain.default_thickness = 0;
    EXPECT_NE(error("zero.hair", hair_bytes(plain)).find("default thickness 0"),
              std::string::npos);
    EXPECT_NE(error("radius.hair", hair_bytes(plain), -1.0f).find("default radius -1"),
              std::string::npos);
    Hair lone = full_hair();
    lone.strands = 1;
    lone.segments = {0};
    lone.points = {1, 2, 3};
    lone.thickness = {0.1f};
    lone.transparency = {0};
    lone.colors = {1, 1, 1};
    EXPECT_NE(error("lone.hair", hair_bytes(lone)).find("no strand of 2 or more points"),
              std::string::npos);
}

}  // namespace
}  // namespace loom::io
