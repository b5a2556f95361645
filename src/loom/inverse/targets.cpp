#include <algorithm>

#include <fmt/format.h>

#include <loom/core/error.h>
#include <loom/inverse/targets.h>

namespace loom::inverse {

Target make_target(const Capture& capture, const Photo& photo,
                   const fiber::Bcsdf& proposal, int size, int spp, int vertices,
                   std::uint64_t seed) {
    const int w = photo.image.width, h = photo.image.height;
    int d = 1;
    for (int k = 2; size > 0 && std::max(w, h) / k >= size; ++k)
        if (w % k == 0 && h % k == 0) d = k;
    require(photo.camera.width == w && photo.camera.height == h,
            fmt::format("photo '{}': the camera's film is {}x{}, the image {}x{}",
                        photo.name, photo.camera.width, photo.camera.height, w, h),
            "invert");
    Target t;
    t.replay = record_photo(capture, photo, proposal, {spp, seed, d, vertices});
    const int rw = t.replay.width, rh = t.replay.height;
    t.pixels.assign(std::size_t(rw) * std::size_t(rh), RGB(0));
    t.mask.assign(t.pixels.size(), 0.0f);
    for (int y = 0; y < rh; ++y)
        for (int x = 0; x < rw; ++x) {
            RGB sum(0);
            float m = 0;
            for (int j = 0; j < d; ++j)
                for (int i = 0; i < d; ++i) {
                    const auto& p = photo.image(x * d + i, y * d + j);
                    sum += RGB(p[0], p[1], p[2]);
                    m += photo.mask ? (
                             (*photo.mask)(x * d + i, y * d + j)[0] > 0.5f ? 1.0f : 0.0f)
                                    : 1.0f;
                }
            const std::size_t k = std::size_t(y) * std::size_t(rw) + std::size_t(x);
            t.pixels[k] = sum / float(d * d);
            t.mask[k] = m / float(d * d) > 0.5f ? 1.0f : 0.0f;
            t.residuals += 3 * int(t.mask[k]);
            for (int c = 0; c < 3; ++c) t.norm += t.mask[k] * sqr(double(t.pixels[k][c]));
        }
    require(t.norm > 0,
            fmt::format("photo '{}' is black where its mask counts", photo.name),
            "invert");
    return t;
}

std::vector<Target> make_targets(const Capture& capture, const std::vector<Photo>& photos,
                                 const fiber::Bcsdf& proposal, int size, int spp,
                                 int vertices, std::uint64_t seed) {
    std::vector<Target> targets;
    for (std::size_t i = 0; i < photos.size(); ++i)
        targets.push_back(make_target(capture, photos[i], proposal, size, spp, vertices,
                                      seed + 977 * i));
    return targets;
}

fit::NormalEquations sum_normal_equations(
    const std::vector<fit::NormalEquations>& parts) {
    fit::NormalEquations sum = parts.front();
    for (std::size_t i = 1; i < parts.size(); ++i) {
        sum.loss += parts[i].loss;
        for (std::size_t k = 0; k < sum.jtj.size(); ++k) sum.jtj[k] += parts[i].jtj[k];
        for (std::size_t k = 0; k < sum.jtr.size(); ++k) sum.jtr[k] += parts[i].jtr[k];
    }
    return sum;
}

}  // namespace loom::inverse
