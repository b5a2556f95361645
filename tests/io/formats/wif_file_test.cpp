// read_wif_file on hand-written Weaving Information Files: the drawdown from tie-up +
// treadling and from a lift plan (with the twill direction of weave_draft.h), sinking
// sheds, colours, units, every quirk the reader accepts with a warning, and the errors
// that name file:line.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <loom/core/error.h>
#include <loom/io/formats/wif_file.h>
#include <loom/yarn/weave_draft.h>

#include "support/temp_dir.h"

namespace loom::io {
namespace {

using test::TempDir;
using Lines = std::vector<std::string>;

const std::string Head =
    "[WIF]\n"
    "Version=1.1\n"
    "Date=April 20, 1997\n"
    "Developers=wif@mhsoft.com\n"
    "Source Program=loom tests\n"
    "[CONTENTS]\n"
    "WEAVING=true\n"
    "WARP=true\n"
    "WEFT=true\n"
    "THREADING=true\n";

std::string weaving(int shafts, int treadles, const std::string& rising = "true") {
    return "[WEAVING]\nShafts=" + std::to_string(shafts)
           + "\nTreadles=" + std::to_string(treadles) + "\nRising Shed=" + rising + "\n";
}

/// [WARP] or [WEFT] with 1 mm spacing and 0.8 mm thickness (no warnings).
std::string threads(const std::string& side, int count) {
    return "[" + side + "]\nThreads=" + std::to_string(count)
           + "\nUnits=Centimeters\nSpacing=0.1\nThickness=0.08\n";
}

/// A numbered section, entry k (from \p first) = values[k]; empty values are left out.
std::string numbered(const std::string& name, const Lines& values, int first = 1) {
    std::string s = "[" + name + "]\n";
    for (std::size_t k = 0; k < values.size(); ++k)
        if (!values[k].empty())
            s += std::to_string(int(k) + first) + "=" + values[k] + "\n";
    return s;
}

/// \p n entries cycling through \p cycle.
Lines repeat(const Lines& cycle, int n) {
    Lines out;
    for (int k = 0; k < n; ++k) out.push_back(cycle[std::size_t(k) % cycle.size()]);
    return out;
}

// A 2/2 twill on 4 shafts, straight threading: under weave_draft.h's orientation (end 1
// at the left, pick 1 at the bottom) pick j raises shafts j+1 and j+2, so the float
// steps one end to the right per pick: a Z twill.
const Lines Straight4 = {"1", "2", "3", "4"};
const Lines TwillShafts = {"1,2", "2,3", "3,4", "4,1"};

std::string twill_by_treadling(int n = 4) {
    return Head + weaving(4, 4) + threads("WARP", n) + threads("WEFT", n)
           + numbered("TIEUP", TwillShafts) + numbered("THREADING", repeat(Straight4, n))
           + numbered("TREADLING", repeat(Straight4, n));
}

std::string twill_by_liftplan(int n = 4) {
    return Head + weaving(4, 0) + threads("WARP", n) + threads("WEFT", n)
           + numbered("THREADING", repeat(Straight4, n))
           + numbered("LIFTPLAN", repeat(TwillShafts, n));
}

std::string plain_wif() {
    return Head + weaving(2, 2) + threads("WARP", 2) + threads("WEFT", 2)
           + numbered("TIEUP", {"1", "2"}) + numbered("THREADING", {"1", "2"})
           + numbered("TREADLING", {"1", "2"});
}

int line_count(const std::string& text) {
    return int(std::count(text.begin(), text.end(), '\n'));
}

bool starts_with(const std::string& s, const std::string& prefix) {
    return s.rfind(prefix, 0) == 0;
}

bool contains(const std::string& s, const std::string& part) {
    return s.find(part) != std::string::npos;
}

/// Every warning names the file first.
void expect_named(const WifDocument& doc, const std::filesystem::path& p) {
    for (const std::string& w : doc.warnings)
        EXPECT_TRUE(starts_with(w, p.string())) << w;
}

/// The one warning that contains \p part (fails if none or several do).
std::string warning_with(const WifDocument& doc, const std::string& part) {
    std::string found;
    int n = 0;
    for (const std::string& w : doc.warnings)
        if (contains(w, part)) {
            found = w;
            ++n;
        }
    EXPECT_EQ(n, 1) << "warnings containing '" << part << "'";
    return found;
}

/// The Error reading \p p throws (message and where), or fails the test.
Error error_of(const std::filesystem::path& p) {
    try {
        read_wif_file(p);
    } catch (const Error& e) {
        return e;
    }
    ADD_FAILURE() << "no error reading " << p;
    return Error("");
}

void expect_z_twill(const yarn::WeaveDraft& d) {
    for (int j = 0; j < d.picks; ++j)
        for (int i = 0; i < d.ends; ++i)
            EXPECT_EQ(d.over(i, j), d.over((i + 1) % d.ends, (j + 1) % d.picks))
                << i << "," << j;
}

std::vector<unsigned char> inverted(std::vector<unsigned char> v) {
    for (unsigned char& x : v) x = !x;
    return v;
}

double srgb_to_linear(double c) {
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

TEST(WifFile, PlainWeaveFromTieUpAndTreadling) {
    TempDir dir("wif");
    auto p = dir.write("plain.wif", plain_wif());
    WifDocument doc = read_wif_file(p);
    const yarn::WeaveDraft& d = doc.draft;
    EXPECT_TRUE(doc.warnings.empty()) << doc.warnings.front();
    EXPECT_EQ(d.ends, 2);
    EXPECT_EQ(d.picks, 2);
    EXPECT_EQ(d.warp_over, yarn::builtin_draft("plain").warp_over);
    EXPECT_EQ(yarn::drawdown_text(d), ".X\nX.\n");
    EXPECT_EQ(d.name, "plain");  // no [TEXT] Title: the file's stem
    for (double s : d.warp_spacing) EXPECT_DOUBLE_EQ(s, 1.0);
    for (double t : d.weft_thickness) EXPECT_DOUBLE_EQ(t, 0.8);
    for (const RGB& c : d.warp_colors) EXPECT_EQ(c[0], Float(1));  // no colours: white
    EXPECT_NO_THROW(d.validate());
}

TEST(WifFile, TwillFromTreadlingIsAZTwill) {
    TempDir dir("wif");
    auto p = dir.write("twill.wif", twill_by_treadling());
    WifDocument doc = read_wif_file(p);
    EXPECT_TRUE(doc.warnings.empty()) << doc.warnings.front();
    ASSERT_EQ(doc.draft.ends, 4);
    ASSERT_EQ(doc.draft.picks, 4);
    expect_z_twill(doc.draft);
    EXPECT_EQ(doc.draft.warp_over, yarn::builtin_draft("twill:2/2").warp_over);
    EXPECT_NE(doc.draft.warp_over, yarn::builtin_draft("twill:2/2:s").warp_over);
}

TEST(WifFile, TwillFromLiftPlanIsTheSame) {
    TempDir dir("wif");
    auto p = dir.write("lift.wif", twill_by_liftplan());
    WifDocument doc = read_wif_file(p);
    EXPECT_TRUE(doc.warnings.empty()) << doc.warnings.front();
    expect_z_twill(doc.draft);
    EXPECT_EQ(doc.draft.warp_over, yarn::builtin_draft("twill:2/2").warp_over);
    EXPECT_EQ(doc.draft.warp_over,
              read_wif_file(dir.write("t.wif", twill_by_treadling())).draft.warp_over);
}

TEST(WifFile, LiftPlanWinsOverTreadlingWithAWarning) {
    TempDir dir("wif");
    // The treadling alone would weave an S twill (treadles in reverse order).
    const std::string text = Head + weaving(4, 4) + threads("WARP", 4)
                             + threads("WEFT", 4) + numbered("TIEUP", TwillShafts)
                             + numbered("THREADING", Straight4)
                             + numbered("TREADLING", {"4", "3", "2", "1"});
    auto treadled = read_wif_file(dir.write("s.wif", text));
    EXPECT_NE(treadled.draft.warp_over, yarn::builtin_draft("twill:2/2").warp_over);
    auto p = dir.write("both.wif", text + numbered("LIFTPLAN", TwillShafts));
    WifDocument doc = read_wif_file(p);
    EXPECT_EQ(doc.draft.warp_over, yarn::builtin_draft("twill:2/2").warp_over);
    ASSERT_EQ(doc.warnings.size(), 1u);
    EXPECT_TRUE(starts_with(
        doc.warnings[0], p.string() + ":" + std::to_string(line_count(text) + 1) + ": "))
        << doc.warnings[0];
    EXPECT_TRUE(contains(doc.warnings[0], "LIFTPLAN")) << doc.warnings[0];
    // An empty [LIFTPLAN] (writers that emit every section) leaves the treadling be.
    auto empty = dir.write("emptylift.wif", text + "[LIFTPLAN]\n; none\n");
    WifDocument e = read_wif_file(empty);
    EXPECT_EQ(e.draft.warp_over, treadled.draft.warp_over);
    EXPECT_TRUE(e.warnings.empty()) << e.warnings.front();
}

TEST(WifFile, SinkingShedInvertsTheDrawdown) {
    TempDir dir("wif");
    const std::string body =
        threads("WARP", 4) + threads("WEFT", 4) + numbered("TIEUP", TwillShafts)
        + numbered("THREADING", Straight4) + numbered("TREADLING", Straight4);
    const auto rising = yarn::builtin_draft("twill:2/2").warp_over;
    for (const char* no : {"false", "False", "off", "NO", "0"}) {
        SCOPED_TRACE(no);
        auto p = dir.write("sink.wif", Head + weaving(4, 4, no) + body);
        WifDocument doc = read_wif_file(p);
        EXPECT_EQ(doc.draft.warp_over, inverted(rising));
        EXPECT_TRUE(doc.warnings.empty());
    }
    for (const char* yes : {"true", "TRUE", "on", "Yes", "1"}) {
        SCOPED_TRACE(yes);
        auto p = dir.write("rise.wif", Head + weaving(4, 4, yes) + body);
        EXPECT_EQ(read_wif_file(p).draft.warp_over, rising);
    }
    // Without Rising Shed the shed rises.
    auto p = dir.write("default.wif", Head + "[WEAVING]\nShafts=4\nTreadles=4\n" + body);
    EXPECT_EQ(read_wif_file(p).draft.warp_over, rising);
    // A lift plan in a sinking shed lists the lowered shafts.
    auto lift = dir.write("sinklift.wif", Head + weaving(4, 0, "false")
                                              + threads("WARP", 4) + threads("WEFT", 4)
                                              + numbered("THREADING", Straight4)
                                              + numbered("LIFTPLAN", TwillShafts));
    EXPECT_EQ(read_wif_file(lift).draft.warp_over, inverted(rising));
}

TEST(WifFile, CrlfReadsTheSameAsLf) {
    TempDir dir("wif");
    std::string lf = "; written on Windows\n" + twill_by_treadling(8)
                     + "[COLOR TABLE]\n1=255,0,0\n[WARP COLORS]\n3=1\n[UNKNOWN]\nx=1\n";
    std::string crlf;
    for (char c : lf) {
        if (c == '\n') crlf += '\r';
        crlf += c;
    }
    WifDocument a = read_wif_file(dir.write("lf.wif", lf));
    auto pc = dir.write("crlf.wif", crlf);
    WifDocument b = read_wif_file(pc);
    EXPECT_EQ(b.draft.warp_over, a.draft.warp_over);
    EXPECT_EQ(b.draft.ends, 8);
    EXPECT_EQ(b.draft.warp_spacing, a.draft.warp_spacing);
    EXPECT_EQ(b.draft.warp_colors[2][0], Float(1));
    EXPECT_EQ(b.draft.warp_colors[2][1], Float(0));
    ASSERT_EQ(b.warnings.size(), a.warnings.size());
    ASSERT_EQ(b.warnings.size(), 1u);  // the unknown section, with the same line number
    EXPECT_EQ(b.warnings[0].substr(pc.string().size()),
              a.warnings[0].substr(dir.path().string().size() + 1 + 6));
    for (const std::string& w : b.warnings) EXPECT_FALSE(contains(w, "\r"));
}

TEST(WifFile, SectionAndKeyNamesAreCaseInsensitive) {
    TempDir dir("wif");
    const std::string odd =
        "[wif]\nversion=1.1\nsource program=x\n"
        "[Weaving]\nshafts=4\ntreadles=4\nrising shed=TRUE\n"
        "[warp]\nthreads=4\nunits=centimeters\nspacing=0.2\nthickness=0.1\ncolor=1\n"
        "[Weft]\nTHREADS=4\nUNITS=CENTIMETERS\nSPACING=0.1\n"
        "[color palette]\nrange=0,255\n[Color Table]\n1=0,0,255\n"
        "[tieup]\n1=1,2\n2=2,3\n3=3,4\n4=4,1\n"
        "[Threading]\n1=1\n2=2\n3=3\n4=4\n"
        "[treadling]\n1=1\n2=2\n3=3\n4=4\n[text]\ntitle=Odd case\n";
    auto p = dir.write("odd.wif", odd);
    WifDocument doc = read_wif_file(p);
    EXPECT_TRUE(doc.warnings.empty()) << doc.warnings.front();
    EXPECT_EQ(doc.draft.warp_over, yarn::builtin_draft("twill:2/2").warp_over);
    EXPECT_DOUBLE_EQ(doc.draft.warp_spacing[0], 2.0);
    EXPECT_DOUBLE_EQ(doc.draft.warp_thickness[0], 1.0);
    EXPECT_DOUBLE_EQ(doc.draft.weft_spacing[0], 1.0);
    EXPECT_DOUBLE_EQ(doc.draft.weft_thickness[0], 0.8);  // 0.8 x spacing by default
    EXPECT_EQ(doc.draft.warp_colors[3][2], Float(1));
    EXPECT_EQ(doc.draft.warp_colors[3][0], Float(0));
    EXPECT_EQ(doc.draft.name, "Odd case");
}

TEST(WifFile, ZeroBasedSectionsReadTheSameWithAWarning) {
    TempDir dir("wif");
    const std::string one_based =
        Head + weaving(4, 4) + threads("WARP", 4) + threads("WEFT", 4)
        + "[COLOR TABLE]\n1=255,0,0\n" + numbered("TIEUP", TwillShafts)
        + numbered("THREADING", Straight4) + numbered("TREADLING", Straight4)
        + numbered("WARP COLORS", {"1", "", "", ""});
    const std::string zero_based =
        Head + weaving(4, 4) + threads("WARP", 4) + threads("WEFT", 4)
        + "[COLOR TABLE]\n1=255,0,0\n" + numbered("TIEUP", TwillShafts, 0)
        + numbered("THREADING", Straight4, 0) + numbered("TREADLING", Straight4, 0)
        + numbered("WARP COLORS", {"1", "", "", ""}, 0);
    WifDocument a = read_wif_file(dir.write("one.wif", one_based));
    auto p = dir.write("zero.wif", zero_based);
    WifDocument b = read_wif_file(p);
    EXPECT_TRUE(a.warnings.empty());
    EXPECT_EQ(b.draft.ends, 4);
    EXPECT_EQ(b.draft.picks, 4);
    EXPECT_EQ(b.draft.warp_over, a.draft.warp_over);
    EXPECT_EQ(b.draft.warp_over, yarn::builtin_draft("twill:2/2").warp_over);
    EXPECT_EQ(b.draft.warp_colors[0][1], Float(0));  // end 0 is red in both
    EXPECT_EQ(a.draft.warp_colors[0][1], Float(0));
    EXPECT_EQ(b.draft.warp_colors[1][1], Float(1));
    EXPECT_FALSE(b.warnings.empty());
    expect_named(b, p);
    for (const char* section : {"[THREADING]", "[TIEUP]", "[TREADLING]", "[WARP COLORS]"})
        EXPECT_TRUE(contains(warning_with(b, section), "0-based")) << section;
}

TEST(WifFile, MissingColourIndexIsWhiteWithAWarning) {
    TempDir dir("wif");
    const std::string before = Head + weaving(2, 2) + "[COLOR TABLE]\n1=0,0,0\n"
                               + threads("WARP", 2) + "Color=7\n";
    const std::string text =
        before + threads("WEFT", 2) + "Color=1\n" + numbered("WEFT COLORS", {"", "9"})
        + numbered("TIEUP", {"1", "2"}) + numbered("THREADING", {"1", "2"})
        + numbered("TREADLING", {"1", "2"});
    auto p = dir.write("colors.wif", text);
    WifDocument doc = read_wif_file(p);
    for (const RGB& c : doc.draft.warp_colors)
        for (int k = 0; k < 3; ++k) EXPECT_EQ(c[k], Float(1));
    EXPECT_EQ(doc.draft.weft_colors[0][0], Float(0));  // colour 1: black
    EXPECT_EQ(doc.draft.weft_colors[1][0], Float(1));  // colour 9: missing, white
    ASSERT_EQ(doc.warnings.size(), 2u);
    expect_named(doc, p);
    EXPECT_TRUE(
        starts_with(warning_with(doc, "colour 7"),
                    p.string() + ":" + std::to_string(line_count(before)) + ": "));
    EXPECT_TRUE(contains(warning_with(doc, "colour 9"), "white"));
}

TEST(WifFile, ColourTableIsNormalisedByRangeAndLinearised) {
    TempDir dir("wif");
    const std::string body = threads("WARP", 2) + "Color=1\n" + threads("WEFT", 2)
                             + "Color=2\n" + numbered("TIEUP", {"1", "2"})
                             + numbered("THREADING", {"1", "2"})
                             + numbered("TREADLING", {"1", "2"});
    auto p = dir.write("range.wif", Head + weaving(2, 2)
                                        + "[COLOR PALETTE]\nEntries=2\nForm=RGB\n"
                                          "Range=0,999\n[COLOR TABLE]\n1=999,0,500\n"
                                          "2=40,999,999\n"
                                        + body);
    WifDocument doc = read_wif_file(p);
    EXPECT_TRUE(doc.warnings.empty()) << doc.warnings.front();
    const RGB warp = doc.draft.warp_colors[0], weft = doc.draft.weft_colors[1];
    EXPECT_FLOAT_EQ(warp[0], 1.0f);  // sRGB 999/999 -> 1
    EXPECT_FLOAT_EQ(warp[1], 0.0f);
    EXPECT_NEAR(warp[2], srgb_to_linear(500.0 / 999), 1e-6);
    EXPECT_NEAR(warp[2], 0.214505, 1e-5);            // the sRGB curve, not 0.5
    EXPECT_NEAR(weft[0], 40.0 / 999 / 12.92, 1e-7);  // the curve's linear toe
    // The default Range is 0,255.
    auto q = dir.write("byte.wif", Head + weaving(2, 2)
                                       + "[COLOR TABLE]\n1=255,128,0\n2=0,0,0\n" + body);
    const RGB byte = read_wif_file(q).draft.warp_colors[1];
    EXPECT_FLOAT_EQ(byte[0], 1.0f);
    EXPECT_NEAR(byte[1], 0.2158605, 1e-6);
    EXPECT_FLOAT_EQ(byte[2], 0.0f);
    // A range with min > 0 shifts.
    auto r = dir.write("shift.wif",
                       Head + weaving(2, 2)
                           + "[COLOR PALETTE]\nRange=100,200\n[COLOR TABLE]\n1=200,100,150\n"
                             "2=0,0,0\n"
                           + body);
    const RGB shifted = read_wif_file(r).draft.warp_colors[0];
    EXPECT_FLOAT_EQ(shifted[0], 1.0f);
    EXPECT_FLOAT_EQ(shifted[1], 0.0f);
    EXPECT_NEAR(shifted[2], srgb_to_linear(0.5), 1e-6);
}

TEST(WifFile, SpacingAndThicknessBecomeMillimetres) {
    TempDir dir("wif");
    const std::string data = numbered("TIEUP", {"1", "2"})
                             + numbered("THREADING", {"1", "2", "1", "2"})
                             + numbered("TREADLING", {"1", "2"});
    struct Case {
        std::string units;
        double spacing, thickness, mm_per_unit;
    };
    for (const Case& c :
         {Case{"Inches", 0.05, 0.04, 25.4}, Case{"inches", 0.1, 0.02, 25.4},
          Case{"Centimeters", 0.12, 0.09, 10.0},
          Case{"Decipoints", 36, 30, 25.4 / 720}}) {
        SCOPED_TRACE(c.units);
        auto num = [](double v) { return std::to_string(v); };
        const std::string text =
            Head + weaving(2, 2) + "[WARP]\nThreads=4\nUnits=" + c.units
            + "\nSpacing=" + num(c.spacing) + "\nThickness=" + num(c.thickness)
            + "\n[WEFT]\nThreads=2\nUnits=" + c.units + "\nSpacing=" + num(2 * c.spacing)
            + "\nThickness=" + num(c.thickness) + "\n" + data + "[WARP SPACING]\n2="
            + num(3 * c.spacing) + "\n[WARP THICKNESS]\n4=" + num(0.5 * c.thickness)
            + "\n[WEFT THICKNESS]\n1=" + num(2 * c.thickness)
            + "\n[WEFT SPACING]\n";  // an empty section is fine
        auto p = dir.write("units.wif", text);
        WifDocument doc = read_wif_file(p);
        EXPECT_TRUE(doc.warnings.empty()) << doc.warnings.front();
        const yarn::WeaveDraft& d = doc.draft;
        const double s = c.spacing * c.mm_per_unit, t = c.thickness * c.mm_per_unit;
        ASSERT_EQ(d.warp_spacing.size(), 4u);
        EXPECT_DOUBLE_EQ(d.warp_spacing[0], s);
        EXPECT_DOUBLE_EQ(d.warp_spacing[1], 3 * s);  // per-thread override
        EXPECT_DOUBLE_EQ(d.warp_spacing[2], s);
        EXPECT_DOUBLE_EQ(d.warp_thickness[0], t);
        EXPECT_DOUBLE_EQ(d.warp_thickness[3], 0.5 * t);
        EXPECT_DOUBLE_EQ(d.weft_spacing[0], 2 * s);
        EXPECT_DOUBLE_EQ(d.weft_spacing[1], 2 * s);
        EXPECT_DOUBLE_EQ(d.weft_thickness[0], 2 * t);
        EXPECT_DOUBLE_EQ(d.weft_thickness[1], t);
    }
    // 1 inch = 25.4 mm and 1 decipoint = 1/720 inch, exactly.
    auto inch = dir.write("inch.wif", Head + weaving(2, 2)
                                          + "[WARP]\nUnits=Inches\nSpacing=1\n"
                                            "[WEFT]\nUnits=Decipoints\nSpacing=720\n"
                                          + data);
    WifDocument doc = read_wif_file(inch);
    EXPECT_DOUBLE_EQ(doc.draft.warp_spacing[0], 25.4);
    EXPECT_DOUBLE_EQ(doc.draft.weft_spacing[0], 25.4);
    EXPECT_DOUBLE_EQ(doc.draft.warp_thickness[0], 0.8 * 25.4);  // default: 0.8 x spacing
    // Without Units the spec's default, decipoints.
    auto bare = dir.write("bare.wif", Head + weaving(2, 2) + "[WARP]\nSpacing=72\n"
                                          + "[WEFT]\nSpacing=72\nThickness=36\n" + data);
    WifDocument b = read_wif_file(bare);
    EXPECT_DOUBLE_EQ(b.draft.warp_spacing[0], 2.54);
    EXPECT_DOUBLE_EQ(b.draft.weft_thickness[0], 1.27);
    EXPECT_TRUE(b.warnings.empty()) << b.warnings.front();
}

TEST(WifFile, SparseThreadColoursFallBackToTheSectionColour) {
    TempDir dir("wif");
    auto p = dir.write(
        "sparse.wif",
        Head + weaving(2, 2) + "[COLOR TABLE]\n1=255,255,255\n2=255,0,0\n3=0,0,255\n"
            + threads("WARP", 6) + "Color=2\n" + threads("WEFT", 4) + "Color=3\n"
            + numbered("WARP COLORS", {"", "3", "", "", "1", ""})
            + numbered("WEFT COLORS", {"2"}) + numbered("TIEUP", {"1", "2"})
            + numbered("THREADING", repeat({"1", "2"}, 6))
            + numbered("TREADLING", repeat({"1", "2"}, 4)));
    WifDocument doc = read_wif_file(p);
    EXPECT_TRUE(doc.warnings.empty()) << doc.warnings.front();
    const auto& w = doc.draft.warp_colors;
    ASSERT_EQ(w.size(), 6u);
    for (int i : {0, 2, 3, 5}) {
        EXPECT_EQ(w[std::size_t(i)][0], Float(1)) << i;  // red, the [WARP] Color
        EXPECT_EQ(w[std::size_t(i)][2], Float(0)) << i;
    }
    EXPECT_EQ(w[1][0], Float(0));  // blue
    EXPECT_EQ(w[1][2], Float(1));
    EXPECT_EQ(w[4][1], Float(1));  // white
    const auto& f = doc.draft.weft_colors;
    ASSERT_EQ(f.size(), 4u);
    EXPECT_EQ(f[0][0], Float(1));  // red
    EXPECT_EQ(f[0][2], Float(0));
    for (int j = 1; j < 4; ++j) EXPECT_EQ(f[std::size_t(j)][2], Float(1)) << j;  // blue
    EXPECT_EQ(f[3][0], Float(0));
}

TEST(WifFile, TieUpBeyondTheDeclaredTreadlesIsAcceptedWithAWarning) {
    TempDir dir("wif");
    const std::string before =
        Head + weaving(4, 2) + threads("WARP", 4) + threads("WEFT", 4);
    auto p = dir.write("tieup.wif", before + numbered("TIEUP", TwillShafts)
                                        + numbered("THREADING", Straight4)
                                        + numbered("TREADLING", Straight4));
    WifDocument doc = read_wif_file(p);
    EXPECT_EQ(doc.draft.warp_over, yarn::builtin_draft("twill:2/2").warp_over);
    ASSERT_EQ(doc.warnings.size(), 1u);
    EXPECT_TRUE(
        starts_with(doc.warnings[0],
                    p.string() + ":" + std::to_string(line_count(before) + 1) + ": "))
        << doc.warnings[0];
    EXPECT_TRUE(contains(doc.warnings[0], "TIEUP")) << doc.warnings[0];
    // A treadle that is not tied up at all lifts nothing, with a warning.
    auto q = dir.write("untied.wif", Head + weaving(2, 2) + threads("WARP", 2)
                                         + threads("WEFT", 2) + numbered("TIEUP", {"1"})
                                         + numbered("THREADING", {"1", "2"})
                                         + numbered("TREADLING", {"1", "2"}));
    WifDocument u = read_wif_file(q);
    EXPECT_EQ(u.draft.warp_over, (std::vector<unsigned char>{1, 0, 0, 0}));
    EXPECT_TRUE(contains(warning_with(u, "treadle 2"), "tied"));
    expect_named(u, q);
}

TEST(WifFile, ShaftsBeyondTheDeclaredCountWarn) {
    TempDir dir("wif");
    auto p = dir.write("shafts.wif", Head + weaving(2, 0) + threads("WARP", 4)
                                         + threads("WEFT", 4)
                                         + numbered("THREADING", Straight4)
                                         + numbered("LIFTPLAN", TwillShafts));
    WifDocument doc = read_wif_file(p);
    EXPECT_EQ(doc.draft.warp_over, yarn::builtin_draft("twill:2/2").warp_over);
    expect_named(doc, p);
    EXPECT_TRUE(contains(warning_with(doc, "shaft 4"), "declares 2"));
}

TEST(WifFile, UnknownSectionsWarnAndPrivateSectionsAreSilent) {
    TempDir dir("wif");
    const std::string text = plain_wif() + "[PRIVATE LOOM SETTINGS]\nSecret=42\n"
                             + "[Private Other Thing]\n1=2\n";
    EXPECT_TRUE(read_wif_file(dir.write("private.wif", text)).warnings.empty());
    auto p = dir.write("unknown.wif", text + "[DOBBY STUFF]\nfoo=bar\n");
    WifDocument doc = read_wif_file(p);
    ASSERT_EQ(doc.warnings.size(), 1u);
    EXPECT_TRUE(starts_with(
        doc.warnings[0], p.string() + ":" + std::to_string(line_count(text) + 1) + ": "))
        << doc.warnings[0];
    EXPECT_TRUE(contains(doc.warnings[0], "DOBBY STUFF"));
    EXPECT_EQ(doc.draft.warp_over, yarn::builtin_draft("plain").warp_over);
    // Known informational sections and unknown keys are not warned about.
    auto q = dir.write(
        "info.wif", plain_wif()
                        + "[NOTES]\n1=first note\n2=\n[WARP SYMBOL PALETTE]\nEntries=1\n"
                          "[WARP SYMBOL TABLE]\n1=x\n[WARP SYMBOLS]\n1=1\n"
                          "[WEFT SPACING ZOOM]\n1=3\n[WEAVING]\nProfile=no\n");
    EXPECT_TRUE(read_wif_file(q).warnings.empty());
}

TEST(WifFile, TitleNamesTheDraft) {
    TempDir dir("wif");
    auto quoted =
        dir.write("q.wif", plain_wif() + "[TEXT]\nTitle=\"Goose eye\"\nAuthor=Someone\n");
    EXPECT_EQ(read_wif_file(quoted).draft.name, "Goose eye");
    auto bare = dir.write("b.wif", plain_wif() + "[TEXT]\nTitle=  Rosepath  \n");
    EXPECT_EQ(read_wif_file(bare).draft.name, "Rosepath");
    auto path = dir.write("w.wif", plain_wif() + "[TEXT]\nTitle=C:\\drafts\\x=1.wif\n");
    EXPECT_EQ(read_wif_file(path).draft.name, "C:\\drafts\\x=1.wif");
    // A quoted title keeps a " ;" inside the quotes; a comment after them goes.
    auto semi = dir.write("s.wif", plain_wif() + "[TEXT]\nTitle=\"Twill ; variant\"\n");
    EXPECT_EQ(read_wif_file(semi).draft.name, "Twill ; variant");
    auto after = dir.write("a.wif", plain_wif() + "[TEXT]\nTitle=\"Twill\" ; note\n");
    EXPECT_EQ(read_wif_file(after).draft.name, "Twill");
    auto empty = dir.write("untitled.wif", plain_wif() + "[TEXT]\nTitle=\n");
    EXPECT_EQ(read_wif_file(empty).draft.name, "untitled");
}

TEST(WifFile, ThreadCountsAreInferredFromTheData) {
    TempDir dir("wif");
    // No [WARP]/[WEFT] Threads=: 6 ends (end 6 is the last threaded), 5 picks.
    auto p = dir.write("infer.wif",
                       Head + weaving(2, 2) + "[WARP]\nUnits=Centimeters\nSpacing=0.1\n"
                           + "[WEFT]\nUnits=Centimeters\nSpacing=0.1\n"
                           + numbered("TIEUP", {"1", "2"})
                           + numbered("THREADING", {"1", "2", "1", "2", "", "2"})
                           + numbered("TREADLING", repeat({"1", "2"}, 5)));
    WifDocument doc = read_wif_file(p);
    EXPECT_TRUE(doc.warnings.empty()) << doc.warnings.front();
    EXPECT_EQ(doc.draft.ends, 6);
    EXPECT_EQ(doc.draft.picks, 5);
    EXPECT_EQ(doc.draft.warp_spacing.size(), 6u);
    EXPECT_EQ(doc.draft.weft_colors.size(), 5u);
    // A declared count beyond the data adds threads; one short of it warns and grows.
    auto more =
        dir.write("more.wif", Head + weaving(2, 2) + threads("WARP", 8)
                                  + threads("WEFT", 1) + numbered("TIEUP", {"1", "2"})
                                  + numbered("THREADING", {"1", "2"})
                                  + numbered("TREADLING", {"1", "2"}));
    WifDocument m = read_wif_file(more);
    EXPECT_EQ(m.draft.ends, 8);
    EXPECT_EQ(m.draft.picks, 2);
    EXPECT_TRUE(contains(warning_with(m, "Threads=1"), "[WEFT]"));
    for (int j = 0; j < 2; ++j)
        for (int i = 2; i < 8; ++i) EXPECT_FALSE(m.draft.over(i, j));
}

TEST(WifFile, UnthreadedEndsAreNeverOver) {
    TempDir dir("wif");
    const Lines threading = {"1", "2", "", "4"};  // end 3 is unthreaded
    for (const char* rising : {"true", "false"}) {
        SCOPED_TRACE(rising);
        auto p =
            dir.write("gap.wif", Head + weaving(4, 4, rising) + threads("WARP", 4)
                                     + threads("WEFT", 4) + numbered("TIEUP", TwillShafts)
                                     + numbered("THREADING", threading)
                                     + numbered("TREADLING", Straight4));
        WifDocument doc = read_wif_file(p);
        const auto twill = yarn::builtin_draft("twill:2/2");
        for (int j = 0; j < 4; ++j) {
            EXPECT_FALSE(doc.draft.over(2, j)) << j;
            for (int i : {0, 1, 3}) {
                bool expected =
                    std::string(rising) == "true" ? twill.over(i, j) : !twill.over(i, j);
                EXPECT_EQ(doc.draft.over(i, j), expected) << i << "," << j;
            }
        }
    }
}

TEST(WifFile, AnEndOnSeveralShaftsRisesWithAnyOfThem) {
    TempDir dir("wif");
    auto p = dir.write("multi.wif", Head + weaving(3, 0) + threads("WARP", 3)
                                        + threads("WEFT", 4)
                                        + numbered("THREADING", {"1", "1,2", " 3 , 1 "})
                                        + numbered("LIFTPLAN", {"1", "2", "3", "2,3"}));
    WifDocument doc = read_wif_file(p);
    EXPECT_TRUE(doc.warnings.empty()) << doc.warnings.front();
    // Rows: pick 0 lifts 1, pick 1 lifts 2, pick 2 lifts 3, pick 3 lifts 2 and 3.
    EXPECT_EQ(doc.draft.warp_over,
              (std::vector<unsigned char>{1, 1, 1, 0, 1, 0, 0, 0, 1, 0, 1, 1}));
    // Multi-treadle picks raise the union of the treadles' shafts.
    auto q = dir.write("skeleton.wif", Head + weaving(4, 4) + threads("WARP", 4)
                                           + threads("WEFT", 2)
                                           + numbered("TIEUP", {"1", "2", "3", "4"})
                                           + numbered("THREADING", Straight4)
                                           + numbered("TREADLING", {"1,3", "2,3,4"}));
    EXPECT_EQ(read_wif_file(q).draft.warp_over,
              (std::vector<unsigned char>{1, 0, 1, 0, 0, 1, 1, 1}));
}

TEST(WifFile, CommentsAndBlankLinesAreSkipped) {
    TempDir dir("wif");
    const std::string text =
        "; a comment before [WIF]\n\n[WIF]\nVersion=1.1\n  ; indented comment\n"
        "Source Program=x\n\n   \n\t\n[WEAVING]\n; comment\nShafts=2 ; trailing comment\n"
        "Treadles=2\nRising Shed=true   ; rising\n\n"
        "[WARP]\nUnits=Centimeters\nSpacing=0.1\n[WEFT]\nUnits=Centimeters\nSpacing=0.1\n"
        "[TIEUP]\n1=1\n\n; treadle 2\n2=2\n[THREADING]\n 1 = 1 \n;2=1\n2=2\n"
        "[TREADLING]\n1=1\n2=2\n\n; the end\n";
    auto p = dir.write("comments.wif", text);
    WifDocument doc = read_wif_file(p);
    EXPECT_TRUE(doc.warnings.empty()) << doc.warnings.front();
    EXPECT_EQ(doc.draft.warp_over, yarn::builtin_draft("plain").warp_over);
}

TEST(WifFile, ThreeTwillRepeatsHaveAFourByFourMinimalRepeat) {
    TempDir dir("wif");
    for (const std::string& text : {twill_by_treadling(12), twill_by_liftplan(12)}) {
        WifDocument doc = read_wif_file(dir.write("repeats.wif", text));
        ASSERT_EQ(doc.draft.ends, 12);
        ASSERT_EQ(doc.draft.picks, 12);
        expect_z_twill(doc.draft);
        yarn::Repeat r = yarn::minimal_repeat(doc.draft);
        EXPECT_EQ(r.ends, 4);
        EXPECT_EQ(r.picks, 4);
        EXPECT_TRUE(r.whole);
        EXPECT_EQ(yarn::crop(doc.draft, r).warp_over,
                  yarn::builtin_draft("twill:2/2").warp_over);
    }
}

TEST(WifFile, MalformedLinesNameTheFileAndLine) {
    TempDir dir("wif");
    // Line 6 has no '='.
    auto p = dir.write("bad.wif",
                       "[WIF]\nVersion=1.1\n\n; comment\n[THREADING]\nthis is not a key\n"
                       "1=1\n");
    Error e = error_of(p);
    EXPECT_EQ(e.where(), p.string() + ":6");
    EXPECT_TRUE(contains(e.message(), "this is not a key")) << e.message();
    EXPECT_TRUE(contains(e.what(), p.string() + ":6")) << e.what();

    // The same deep in a full file, with CRLF line ends.
    const std::string good = twill_by_treadling();
    std::string crlf;
    for (char c : good + "[TEXT]\nTitle\n") {
        if (c == '\n') crlf += '\r';
        crlf += c;
    }
    auto q = dir.write("deep.wif", crlf);
    EXPECT_EQ(error_of(q).where(),
              q.string() + ":" + std::to_string(line_count(good) + 2));

    auto header = dir.write("header.wif", "[WIF]\nVersion=1.1\n[THREADING\n");
    EXPECT_EQ(error_of(header).where(), header.string() + ":3");
    auto before = dir.write("before.wif", "Version=1.1\n[WIF]\n");
    EXPECT_EQ(error_of(before).where(), before.string() + ":1");
}

TEST(WifFile, BadValuesNameTheFileAndLine) {
    TempDir dir("wif");
    const std::string before = Head + weaving(2, 2) + threads("WARP", 2)
                               + threads("WEFT", 2) + numbered("TIEUP", {"1", "2"})
                               + "[THREADING]\n1=1\n";
    auto shaft =
        dir.write("shaft.wif", before + "2=two\n" + numbered("TREADLING", {"1"}));
    Error e = error_of(shaft);
    EXPECT_EQ(e.where(), shaft.string() + ":" + std::to_string(line_count(before) + 1));
    EXPECT_TRUE(contains(e.message(), "two")) << e.message();

    auto list =
        dir.write("list.wif", before + "2=1,2.5\n" + numbered("TREADLING", {"1"}));
    EXPECT_EQ(error_of(list).where(),
              list.string() + ":" + std::to_string(line_count(before) + 1));

    auto key = dir.write("key.wif", before + "second=2\n" + numbered("TREADLING", {"1"}));
    EXPECT_EQ(error_of(key).where(),
              key.string() + ":" + std::to_string(line_count(before) + 1));

    const std::string head = Head + "[WEAVING]\nShafts=2\n";
    auto boolean =
        dir.write("bool.wif", head + "Rising Shed=maybe\n" + threads("WARP", 2)
                                  + threads("WEFT", 2) + numbered("TIEUP", {"1", "2"})
                                  + numbered("THREADING", {"1", "2"})
                                  + numbered("TREADLING", {"1", "2"}));
    Error b = error_of(boolean);
    EXPECT_EQ(b.where(), boolean.string() + ":" + std::to_string(line_count(head) + 1));
    EXPECT_TRUE(contains(b.message(), "maybe")) << b.message();

    auto spacing = dir.write("spacing.wif", plain_wif() + "[WARP SPACING]\n1=-0.1\n");
    EXPECT_EQ(error_of(spacing).where(),
              spacing.string() + ":" + std::to_string(line_count(plain_wif()) + 2));

    auto range = dir.write("range.wif", plain_wif() + "[COLOR PALETTE]\nRange=255,0\n");
    EXPECT_EQ(error_of(range).where(),
              range.string() + ":" + std::to_string(line_count(plain_wif()) + 2));

    auto rgb = dir.write("rgb.wif", plain_wif() + "[COLOR TABLE]\n1=1,2\n");
    EXPECT_EQ(error_of(rgb).where(),
              rgb.string() + ":" + std::to_string(line_count(plain_wif()) + 2));

    auto zero = dir.write("zero.wif", plain_wif() + "[WEFT]\nThreads=0\n");
    EXPECT_EQ(error_of(zero).where(),
              zero.string() + ":" + std::to_string(line_count(plain_wif()) + 2));
}

TEST(WifFile, FilesWithoutADrawdownNameTheFile) {
    TempDir dir("wif");
    const std::string body = weaving(2, 2) + threads("WARP", 2) + threads("WEFT", 2)
                             + numbered("TIEUP", {"1", "2"});
    const std::string threading = numbered("THREADING", {"1", "2"});
    const std::string treadling = numbered("TREADLING", {"1", "2"});

    auto no_wif = dir.write("nowif.wif", body + threading + treadling);
    Error a = error_of(no_wif);
    EXPECT_EQ(a.where(), no_wif.string());
    EXPECT_TRUE(contains(a.message(), "[WIF]")) << a.message();

    auto no_threading = dir.write("nothreading.wif", Head + body + treadling);
    Error b = error_of(no_threading);
    EXPECT_EQ(b.where(), no_threading.string());
    EXPECT_TRUE(contains(b.message(), "THREADING")) << b.message();
    auto empty_threading =
        dir.write("emptythreading.wif", Head + body + "[THREADING]\n" + treadling);
    EXPECT_EQ(error_of(empty_threading).where(), empty_threading.string());

    auto no_picks = dir.write("nopicks.wif", Head + body + threading);
    Error c = error_of(no_picks);
    EXPECT_EQ(c.where(), no_picks.string());
    EXPECT_TRUE(contains(c.message(), "TREADLING")) << c.message();
    EXPECT_TRUE(contains(c.message(), "LIFTPLAN")) << c.message();

    // Empty pick sections are no drawdown either.
    auto empty_picks = dir.write("emptypicks.wif",
                                 Head + body + threading + "[TREADLING]\n[LIFTPLAN]\n");
    EXPECT_EQ(error_of(empty_picks).where(), empty_picks.string());

    const auto missing = dir.path() / "no_such.wif";
    Error d = error_of(missing);
    EXPECT_EQ(d.where(), missing.string());
    EXPECT_TRUE(contains(d.message(), "cannot open")) << d.message();
    EXPECT_EQ(error_of(dir.path()).where(), dir.path().string());  // a directory

    auto empty = dir.write("empty.wif", "");
    EXPECT_EQ(error_of(empty).where(), empty.string());
}

}  // namespace
}  // namespace loom::io
