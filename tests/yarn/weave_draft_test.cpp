// Built-in weave drafts (plain, basket, twill, satin): their drawdowns, the twill
// direction convention of weave_draft.h, the satin binding rule; minimal_repeat, crop,
// drawdown_text, and the errors for bad pattern specs and inconsistent drafts.

#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include <loom/core/error.h>
#include <loom/yarn/weave_draft.h>

namespace loom::yarn {
namespace {

int mod(int a, int n) {
    return ((a % n) + n) % n;
}

/// \p d repeated across and up, cut to \p ends x \p picks, threads like \p d's first.
WeaveDraft tile(const WeaveDraft& d, int ends, int picks) {
    WeaveDraft t = d;
    t.ends = ends;
    t.picks = picks;
    t.warp_over.assign(std::size_t(ends) * picks, 0);
    for (int j = 0; j < picks; ++j)
        for (int i = 0; i < ends; ++i)
            t.warp_over[std::size_t(j) * ends + i] = d.over(i % d.ends, j % d.picks);
    t.warp_colors.assign(std::size_t(ends), d.warp_colors.front());
    t.warp_spacing.assign(std::size_t(ends), d.warp_spacing.front());
    t.warp_thickness.assign(std::size_t(ends), d.warp_thickness.front());
    t.weft_colors.assign(std::size_t(picks), d.weft_colors.front());
    t.weft_spacing.assign(std::size_t(picks), d.weft_spacing.front());
    t.weft_thickness.assign(std::size_t(picks), d.weft_thickness.front());
    return t;
}

int warp_overs_in_pick(const WeaveDraft& d, int j) {
    int n = 0;
    for (int i = 0; i < d.ends; ++i) n += d.over(i, j);
    return n;
}

int warp_overs_in_end(const WeaveDraft& d, int i) {
    int n = 0;
    for (int j = 0; j < d.picks; ++j) n += d.over(i, j);
    return n;
}

/// The single end on pick \p j where the weft is over (satin binding point), or -1.
int binding_end(const WeaveDraft& d, int j) {
    int found = -1;
    for (int i = 0; i < d.ends; ++i)
        if (!d.over(i, j)) {
            if (found >= 0) return -1;
            found = i;
        }
    return found;
}

void expect_consistent(const WeaveDraft& d, int ends, int picks) {
    EXPECT_EQ(d.ends, ends);
    EXPECT_EQ(d.picks, picks);
    ASSERT_EQ(d.warp_over.size(), std::size_t(ends) * picks);
    EXPECT_NO_THROW(d.validate());
    // White threads, 1 mm apart, all of one thickness that lets round yarns interlace
    // (spacing >= sqrt(3) x thickness, weave_draft.h).
    for (const auto* list : {&d.warp_spacing, &d.weft_spacing})
        for (double s : *list) EXPECT_EQ(s, 1.0);
    const double thickness = d.warp_thickness.front();
    EXPECT_GT(thickness, 0);
    EXPECT_LE(thickness * std::sqrt(3.0), 1.0);
    for (const auto* list : {&d.warp_thickness, &d.weft_thickness})
        for (double t : *list) EXPECT_EQ(t, thickness);
    for (const auto* list : {&d.warp_colors, &d.weft_colors})
        for (const RGB& c : *list)
            for (int k = 0; k < 3; ++k) EXPECT_EQ(c[k], Float(1));
}

TEST(WeaveDraft, PlainIsACheckerboardWithTheWarpOverAtTheOrigin) {
    WeaveDraft d = builtin_draft("plain");
    expect_consistent(d, 2, 2);
    EXPECT_EQ(d.name, "plain");
    EXPECT_TRUE(d.over(0, 0));
    EXPECT_FALSE(d.over(1, 0));
    EXPECT_FALSE(d.over(0, 1));
    EXPECT_TRUE(d.over(1, 1));
    EXPECT_EQ(d.warp_over, (std::vector<unsigned char>{1, 0, 0, 1}));
}

TEST(WeaveDraft, BasketsAreBlocksOfPlainWeave) {
    WeaveDraft b = builtin_draft("basket");
    expect_consistent(b, 4, 4);
    for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 4; ++i)
            EXPECT_EQ(b.over(i, j), (i / 2 + j / 2) % 2 == 0) << i << "," << j;
    EXPECT_EQ(drawdown_text(b), "..XX\n..XX\nXX..\nXX..\n");

    WeaveDraft b3 = builtin_draft("basket:3");
    expect_consistent(b3, 6, 6);
    for (int j = 0; j < 6; ++j)
        for (int i = 0; i < 6; ++i)
            EXPECT_EQ(b3.over(i, j), (i / 3 + j / 3) % 2 == 0) << i << "," << j;
    EXPECT_EQ(builtin_draft("basket:2").warp_over, b.warp_over);
}

TEST(WeaveDraft, TwillsRunInTheirDirectionWithUpEndsPerPick) {
    for (auto [up, down] : {std::pair{2, 1}, std::pair{2, 2}, std::pair{3, 1}}) {
        const std::string ud = std::to_string(up) + "/" + std::to_string(down);
        const int n = up + down;
        WeaveDraft z = builtin_draft("twill:" + ud);
        WeaveDraft zz = builtin_draft("twill:" + ud + ":z");
        WeaveDraft s = builtin_draft("twill:" + ud + ":s");
        SCOPED_TRACE(ud);
        expect_consistent(z, n, n);
        expect_consistent(s, n, n);
        EXPECT_EQ(zz.warp_over, z.warp_over);  // Z is the default
        for (int j = 0; j < n; ++j) {
            EXPECT_EQ(warp_overs_in_pick(z, j), up);
            EXPECT_EQ(warp_overs_in_pick(s, j), up);
            for (int i = 0; i < n; ++i) {
                // Z rises to the right, S to the left.
                EXPECT_EQ(z.over(i, j), z.over(mod(i + 1, n), mod(j + 1, n)));
                EXPECT_EQ(s.over(i, j), s.over(mod(i - 1, n), mod(j + 1, n)));
            }
        }
        EXPECT_NE(z.warp_over, s.warp_over);
        // Mirror images: S(i, j) == Z(c - i, j) for some shift c.
        bool mirrored = false;
        for (int c = 0; c < n && !mirrored; ++c) {
            bool all = true;
            for (int j = 0; j < n; ++j)
                for (int i = 0; i < n; ++i)
                    all = all && s.over(i, j) == z.over(mod(c - i, n), j);
            mirrored = all;
        }
        EXPECT_TRUE(mirrored);
    }
}

TEST(WeaveDraft, SatinsBindOncePerPickAndEndAndNeverNextToTheLastBinding) {
    for (const char* spec : {"satin:5", "satin:8", "satin:8:5", "satin:5:3", "satin:7"}) {
        SCOPED_TRACE(spec);
        WeaveDraft d = builtin_draft(spec);
        const int n = d.ends;
        expect_consistent(d, n, n);
        for (int k = 0; k < n; ++k) {
            EXPECT_EQ(warp_overs_in_pick(d, k), n - 1);  // warp-faced
            EXPECT_EQ(warp_overs_in_end(d, k), n - 1);
        }
        for (int j = 0; j < n; ++j) {
            int a = binding_end(d, j), b = binding_end(d, (j + 1) % n);
            ASSERT_GE(a, 0);
            ASSERT_GE(b, 0);
            int move = mod(b - a, n);
            EXPECT_NE(move, 0);
            EXPECT_NE(move, 1);
            EXPECT_NE(move, n - 1);
        }
    }
    EXPECT_EQ(builtin_draft("satin:5").ends, 5);
    EXPECT_EQ(builtin_draft("satin:8").ends, 8);
    // The documented default moves: 2 for 5 shafts, 3 for 8; an explicit move is used.
    EXPECT_EQ(binding_end(builtin_draft("satin:5"), 1)
                  - binding_end(builtin_draft("satin:5"), 0),
              2);
    WeaveDraft s8 = builtin_draft("satin:8"), s85 = builtin_draft("satin:8:5");
    EXPECT_EQ(mod(binding_end(s8, 1) - binding_end(s8, 0), 8), 3);
    EXPECT_EQ(mod(binding_end(s85, 1) - binding_end(s85, 0), 8), 5);
    EXPECT_NE(s8.warp_over, s85.warp_over);
}

TEST(WeaveDraft, MinimalRepeatOfEachBuiltinIsItsSize) {
    for (const char* spec :
         {"plain", "basket", "basket:3", "twill:2/1", "twill:2/2", "twill:3/1",
          "twill:2/2:s", "twill:3/1:s", "satin:5", "satin:8", "satin:8:5"}) {
        SCOPED_TRACE(spec);
        WeaveDraft d = builtin_draft(spec);
        Repeat r = minimal_repeat(d);
        EXPECT_EQ(r.ends, d.ends);
        EXPECT_EQ(r.picks, d.picks);
        EXPECT_TRUE(r.whole);
    }
    EXPECT_EQ(minimal_repeat(builtin_draft("plain")).ends, 2);
    EXPECT_EQ(minimal_repeat(builtin_draft("basket")).ends, 4);
    EXPECT_EQ(minimal_repeat(builtin_draft("twill:3/1")).picks, 4);
}

TEST(WeaveDraft, MinimalRepeatOfATilingIsTheTile) {
    for (const char* spec : {"twill:2/1", "twill:2/2", "twill:3/1:s", "satin:5"}) {
        SCOPED_TRACE(spec);
        WeaveDraft one = builtin_draft(spec);
        const int n = one.ends;
        WeaveDraft t = tile(one, 3 * n, 2 * n);
        ASSERT_NO_THROW(t.validate());
        Repeat r = minimal_repeat(t);
        EXPECT_EQ(r.ends, n);
        EXPECT_EQ(r.picks, n);
        EXPECT_TRUE(r.whole);
        WeaveDraft c = crop(t, r);
        EXPECT_EQ(c.warp_over, one.warp_over);
    }
    // 7 ends (and 5 picks) of a 3-repeat: the repeat is found, but not whole.
    WeaveDraft cut = tile(builtin_draft("twill:2/1"), 7, 5);
    Repeat r = minimal_repeat(cut);
    EXPECT_EQ(r.ends, 3);
    EXPECT_EQ(r.picks, 3);
    EXPECT_FALSE(r.whole);
    Repeat ends_only = minimal_repeat(tile(builtin_draft("twill:2/1"), 7, 6));
    EXPECT_EQ(ends_only.ends, 3);
    EXPECT_EQ(ends_only.picks, 3);
    EXPECT_FALSE(ends_only.whole);
}

TEST(WeaveDraft, MinimalRepeatComparesEveryPairOfColumnsAndRows) {
    // Columns A B A C (A = over on pick 0, B = pick 1, C = both): A recurs every 2 ends
    // but B and C differ, so nothing shorter than 4 repeats.
    WeaveDraft d = tile(builtin_draft("plain"), 4, 2);
    d.warp_over = {1, 0, 1, 1,   // pick 0
                   0, 1, 0, 1};  // pick 1
    Repeat r = minimal_repeat(d);
    EXPECT_EQ(r.ends, 4);
    EXPECT_EQ(r.picks, 2);
    EXPECT_TRUE(r.whole);
    // The transpose: rows A B A C.
    WeaveDraft t = tile(builtin_draft("plain"), 2, 4);
    t.warp_over = {1, 0, 0, 1, 1, 0, 1, 1};
    EXPECT_EQ(minimal_repeat(t).picks, 4);
    EXPECT_EQ(minimal_repeat(t).ends, 2);
    // A B A B A: repeat 2, not whole.
    WeaveDraft p = tile(builtin_draft("plain"), 5, 2);
    Repeat rp = minimal_repeat(p);
    EXPECT_EQ(rp.ends, 2);
    EXPECT_EQ(rp.picks, 2);
    EXPECT_FALSE(rp.whole);
}

TEST(WeaveDraft, CropKeepsTheLowerLeftCorner) {
    WeaveDraft big = tile(builtin_draft("twill:2/2"), 8, 8);
    for (int i = 0; i < 8; ++i) {
        big.warp_colors[std::size_t(i)] = RGB(Float(i) / 8);
        big.warp_spacing[std::size_t(i)] = 1 + i;
    }
    for (int j = 0; j < 8; ++j) big.weft_thickness[std::size_t(j)] = 0.1 * (j + 1);
    WeaveDraft c = crop(big, Repeat{3, 2, false});
    EXPECT_EQ(c.ends, 3);
    EXPECT_EQ(c.picks, 2);
    ASSERT_NO_THROW(c.validate());
    for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 3; ++i) EXPECT_EQ(c.over(i, j), big.over(i, j));
    for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(c.warp_colors[std::size_t(i)][0], Float(i) / 8);
        EXPECT_EQ(c.warp_spacing[std::size_t(i)], 1 + i);
    }
    EXPECT_EQ(c.weft_thickness, (std::vector<double>{0.1, 0.2}));
    EXPECT_EQ(c.weft_colors.size(), 2u);
    EXPECT_EQ(c.warp_thickness.size(), 3u);
    EXPECT_EQ(c.weft_spacing.size(), 2u);
    EXPECT_EQ(crop(big, Repeat{8, 8, true}).warp_over, big.warp_over);
}

TEST(WeaveDraft, DrawdownTextPutsTheTopPickFirst) {
    EXPECT_EQ(drawdown_text(builtin_draft("plain")), ".X\nX.\n");
    // Z twill 2/1: pick 0 (last line) has ends 0, 1 over; the diagonal rises to the
    // right.
    EXPECT_EQ(drawdown_text(builtin_draft("twill:2/1")), "X.X\n.XX\nXX.\n");
    EXPECT_EQ(drawdown_text(builtin_draft("twill:2/1:s")), ".XX\nX.X\nXX.\n");
}

TEST(WeaveDraft, BadSpecsThrowForThePatternFlag) {
    for (const char* spec : {"weave",        "",           "twill",
                             "twill:2",      "twill:2/x",  "twill:0/2",
                             "twill:2/2:q",  "twill:2/2:", "twill:/2",
                             "twill:2/2/2",  "satin:4",    "satin:6:3",
                             "satin:5:1",    "satin:5:4",  "satin:5:5",
                             "satin:6",      "satin",      "basket:0",
                             "basket:x",     "basket:2:2", "plain:2",
                             "twill:2/1001", "Plain"}) {
        SCOPED_TRACE(spec);
        try {
            builtin_draft(spec);
            ADD_FAILURE() << "no error for '" << spec << "'";
        } catch (const Error& e) {
            EXPECT_EQ(e.where(), "--pattern");
            EXPECT_FALSE(e.message().empty());
        }
    }
}

TEST(WeaveDraft, ValidateRejectsInconsistentDrafts) {
    const WeaveDraft good = builtin_draft("twill:2/2");
    EXPECT_NO_THROW(good.validate());
    auto rejects = [](WeaveDraft d) {
        try {
            d.validate();
        } catch (const Error& e) {
            EXPECT_EQ(e.where(), d.name.empty() ? "weave draft" : d.name);
            return true;
        }
        return false;
    };
    WeaveDraft d = good;
    d.warp_over.pop_back();
    EXPECT_TRUE(rejects(d));
    d = good;
    d.warp_colors.pop_back();
    EXPECT_TRUE(rejects(d));
    d = good;
    d.weft_colors.emplace_back(1);
    EXPECT_TRUE(rejects(d));
    d = good;
    d.warp_spacing.pop_back();
    EXPECT_TRUE(rejects(d));
    d = good;
    d.warp_thickness.push_back(0.8);
    EXPECT_TRUE(rejects(d));
    d = good;
    d.weft_spacing.pop_back();
    EXPECT_TRUE(rejects(d));
    d = good;
    d.weft_thickness.pop_back();
    EXPECT_TRUE(rejects(d));
    d = good;
    d.warp_spacing[1] = 0;
    EXPECT_TRUE(rejects(d));
    d = good;
    d.weft_spacing[2] = -1;
    EXPECT_TRUE(rejects(d));
    d = good;
    d.warp_thickness[0] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_TRUE(rejects(d));
    d = good;
    d.weft_thickness[3] = std::numeric_limits<double>::infinity();
    EXPECT_TRUE(rejects(d));
    d = WeaveDraft{};
    EXPECT_TRUE(rejects(d));  // 0 x 0
    d = WeaveDraft{};
    try {
        d.validate();
        ADD_FAILURE();
    } catch (const Error& e) {
        EXPECT_EQ(e.where(), "weave draft");  // an unnamed draft
    }
}

}  // namespace
}  // namespace loom::yarn
