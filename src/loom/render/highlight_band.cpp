#include <algorithm>
#include <cmath>

#include <loom/core/error.h>
#include <loom/render/highlight_band.h>

namespace loom::render {

std::vector<double> column_profile(const Image& image, int row0, int row1) {
    require(0 <= row0 && row0 < row1 && row1 <= image.height,
            "the profile's rows must lie in the image", "band");
    std::vector<double> profile(std::size_t(image.width), 0.0);
    for (int y = row0; y < row1; ++y)
        for (int x = 0; x < image.width; ++x)
            profile[std::size_t(x)] += double(luminance(image(x, y)));
    for (double& v : profile) v /= double(row1 - row0);
    return profile;
}

namespace {

/// Where the profile falls to \p level walking from column \p from by \p step (-1 or +1)
/// within [lo, hi]: the crossing between two columns, interpolated; nan if it never does.
double crossing(const std::vector<double>& p, int from, int step, int lo, int hi,
                double level) {
    for (int x = from; x + step >= lo && x + step <= hi; x += step) {
        const double a = p[std::size_t(x)], b = p[std::size_t(x + step)];
        if (b < level) return double(x) + step * (a - level) / (a - b);
    }
    return std::nan("");
}

}  // namespace

HighlightBand measure_band(const std::vector<double>& profile) {
    const int n = int(profile.size());
    require(n >= 25, "a band profile needs at least 25 columns", "band");
    const int edge = std::max(1, n / 25);
    double background = 0;
    for (int k = 0; k < edge; ++k)
        background += profile[std::size_t(k)] + profile[std::size_t(n - 1 - k)];
    background /= 2.0 * edge;
    // The widest run brighter than the background.
    HighlightBand b;
    for (int x = 0, start = -1; x <= n; ++x) {
        const bool in = x < n && profile[std::size_t(x)] > 2 * background;
        if (in && start < 0) start = x;
        if (!in && start >= 0) {
            if (x - 1 - start > b.last - b.first) b.first = start, b.last = x - 1;
            start = -1;
        }
    }
    require(b.last - b.first >= 10, "no cylinder brighter than the background", "band");
    std::vector<double> on(profile.begin() + b.first, profile.begin() + b.last + 1);
    std::nth_element(on.begin(), on.begin() + long(on.size() / 10), on.end());
    b.base = on[on.size() / 10];
    const int at =
        int(std::max_element(profile.begin() + b.first, profile.begin() + b.last + 1)
            - profile.begin());
    b.top = profile[std::size_t(at)];
    b.peak = at;
    const auto level = [&](double f) { return b.base + f * (b.top - b.base); };
    const double half_l = crossing(profile, at, -1, b.first, b.last, level(0.5)),
                 half_r = crossing(profile, at, 1, b.first, b.last, level(0.5));
    const double lo_l = crossing(profile, at, -1, b.first, b.last, level(0.1)),
                 lo_r = crossing(profile, at, 1, b.first, b.last, level(0.1));
    const double hi_l = crossing(profile, at, -1, b.first, b.last, level(0.9)),
                 hi_r = crossing(profile, at, 1, b.first, b.last, level(0.9));
    require(std::isfinite(half_l) && std::isfinite(half_r) && std::isfinite(lo_l)
                && std::isfinite(lo_r) && std::isfinite(hi_l) && std::isfinite(hi_r),
            "the highlight band reaches the cylinder's edge", "band");
    const double across = double(b.last - b.first + 1);
    b.width = half_r - half_l;
    b.rise = 0.5 * ((hi_l - lo_l) + (lo_r - hi_r));
    b.relative_width = b.width / across;
    b.relative_rise = b.rise / across;
    return b;
}

}  // namespace loom::render
