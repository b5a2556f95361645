#include <algorithm>
#include <cmath>
#include <limits>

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

/// A box of width \p w centred at \p c, its edges blurred by a Gaussian of deviation
/// \p sigma, at \p x: 1 inside, 0 far outside.
double blurred_box(double x, double c, double w, double sigma) {
    const double k = 1 / (sigma * std::sqrt(2.0));
    return 0.5 * (std::erf((x - c + 0.5 * w) * k) - std::erf((x - c - 0.5 * w) * k));
}

/// The squared residual of the best A box + a + b x over columns [lo, hi] for the
/// given box (its height and pedestal are linear: solved exactly), infinite if the
/// fitted height is not positive.
double box_residual(const std::vector<double>& p, int lo, int hi, double c, double w,
                    double sigma) {
    // Normal equations of the basis (box, 1, x - c).
    double m[3][3] = {}, r[3] = {};
    for (int x = lo; x <= hi; ++x) {
        const double f[3] = {blurred_box(x, c, w, sigma), 1.0, x - c};
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) m[i][j] += f[i] * f[j];
            r[i] += f[i] * p[std::size_t(x)];
        }
    }
    // Cramer's rule: three unknowns.
    auto det = [](const double(&a)[3][3]) {
        return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
               - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
               + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
    };
    const double d = det(m);
    if (!(std::abs(d) > 1e-300)) return std::numeric_limits<double>::infinity();
    double coef[3];
    for (int k = 0; k < 3; ++k) {
        double mk[3][3];
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) mk[i][j] = j == k ? r[i] : m[i][j];
        coef[k] = det(mk) / d;
    }
    if (!(coef[0] > 0)) return std::numeric_limits<double>::infinity();
    double sum = 0;
    for (int x = lo; x <= hi; ++x) {
        const double e = coef[0] * blurred_box(x, c, w, sigma) + coef[1]
                         + coef[2] * (x - c) - p[std::size_t(x)];
        sum += e * e;
    }
    return sum;
}

/// The blur (deviation, pixels) of the box that fits the band between its half-height
/// crossings \p half_l and \p half_r best, over the columns within a band width of
/// them (clipped to [lo, hi]): a grid over centre, width and log blur, refined around
/// the best point five times.
double fitted_blur(const std::vector<double>& p, double half_l, double half_r, int lo,
                   int hi) {
    const double fwhm = half_r - half_l;
    const int a = std::max(lo, int(std::floor(half_l - fwhm))),
              b = std::min(hi, int(std::ceil(half_r + fwhm)));
    // Ranges: the centre within the band, the width up to 1.5 FWHM, the blur from
    // 0.2 px to a band width (searched in its logarithm).
    double c0 = half_l, c1 = half_r, w0 = 0, w1 = 1.5 * fwhm;
    double l0 = std::log(0.2), l1 = std::log(std::max(0.5, fwhm));
    double best_c = 0.5 * (c0 + c1), best_w = fwhm, best_l = 0.5 * (l0 + l1);
    constexpr int n = 12;
    for (int level = 0; level < 6; ++level) {
        double best = std::numeric_limits<double>::infinity();
        for (int i = 0; i <= n; ++i)
            for (int j = 0; j <= n; ++j)
                for (int k = 0; k <= n; ++k) {
                    const double c = c0 + (c1 - c0) * i / n, w = w0 + (w1 - w0) * j / n,
                                 l = l0 + (l1 - l0) * k / n;
                    const double e = box_residual(p, a, b, c, w, std::exp(l));
                    if (e < best) best = e, best_c = c, best_w = w, best_l = l;
                }
        // Zoom to two grid steps around the best point.
        const double dc = 2 * (c1 - c0) / n, dw = 2 * (w1 - w0) / n,
                     dl = 2 * (l1 - l0) / n;
        c0 = best_c - dc, c1 = best_c + dc;
        w0 = std::max(0.0, best_w - dw), w1 = best_w + dw;
        l0 = best_l - dl, l1 = best_l + dl;
    }
    return std::exp(best_l);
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
    const double half = 0.5 * (b.base + b.top);
    const double half_l = crossing(profile, at, -1, b.first, b.last, half),
                 half_r = crossing(profile, at, 1, b.first, b.last, half);
    require(std::isfinite(half_l) && std::isfinite(half_r),
            "the highlight band reaches the cylinder's edge", "band");
    const double across = double(b.last - b.first + 1);
    b.width = half_r - half_l;
    // The 10-90 % rise of an edge blurred by a Gaussian: 2 z(0.9) sigma.
    b.edge =
        2 * 1.2815515655446004 * fitted_blur(profile, half_l, half_r, b.first, b.last);
    b.relative_width = b.width / across;
    b.relative_edge = b.edge / across;
    return b;
}

}  // namespace loom::render
