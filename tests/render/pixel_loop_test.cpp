#include <atomic>
#include <vector>

#include <gtest/gtest.h>

#include <loom/render/pixel_loop.h>

namespace loom::render {
namespace {

// Every pixel of a 37 x 21 image (partial tiles at the right and bottom) is visited
// once, in the tile that holds it, with the stream Rng(seed, y width + x).
TEST(PixelLoop, VisitsEveryPixelOnceWithItsOwnStream) {
    const PixelLoop loop{37, 21, 9, "", nullptr};
    EXPECT_EQ(loop.tiles(), 3 * 2);
    std::vector<int> visits(37 * 21, 0);
    std::vector<std::uint32_t> first(37 * 21, 0);
    std::vector<int> tile_of(37 * 21, -1);
    const int done = loop.run([&](int tile, int x, int y, Rng& rng) {
        const std::size_t i = std::size_t(y) * 37 + std::size_t(x);
        ++visits[i];
        first[i] = rng.next_u32();
        tile_of[i] = tile;
    });
    EXPECT_EQ(done, 6);
    for (int y = 0; y < 21; ++y)
        for (int x = 0; x < 37; ++x) {
            const std::size_t i = std::size_t(y) * 37 + std::size_t(x);
            EXPECT_EQ(visits[i], 1);
            EXPECT_EQ(tile_of[i], y / 16 * 3 + x / 16);
            Rng expected(9, i);
            EXPECT_EQ(first[i], expected.next_u32());
        }
}

// A stop flag set before the run skips every tile.
TEST(PixelLoop, AStopFlagSkipsTheTilesNotStarted) {
    const std::atomic<bool> stop{true};
    const PixelLoop loop{40, 40, 1, "", &stop};
    int visited = 0;
    EXPECT_EQ(loop.run([&](int, int, int, Rng&) { ++visited; }), 0);
    EXPECT_EQ(visited, 0);
}

}  // namespace
}  // namespace loom::render
