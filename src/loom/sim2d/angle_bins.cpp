#include <algorithm>
#include <cmath>
#include <numbers>

#include <loom/sim2d/angle_bins.h>

namespace loom::sim2d {

int exact_azimuth_bin(float dx, float dy, int bins) {
    const double u =
        (std::atan2(double(dy), double(dx)) + std::numbers::pi) / (2 * std::numbers::pi);
    return std::min(bins - 1, std::max(0, int(u * bins)));
}

int azimuth_bin(float dx, float dy, int bins) {
    constexpr double pi = std::numbers::pi;
    const double x = dx, y = dy, ax = std::abs(x), ay = std::abs(y);
    const double hi = std::max(ax, ay);
    if (!(hi > 0)) return exact_azimuth_bin(dx, dy, bins);  // no direction, or NaN
    const double t = std::min(ax, ay) / hi, t2 = t * t;
    const double a =
        t
        * (0.9998660
           + t2 * (-0.3302995 + t2 * (0.1801410 + t2 * (-0.0851330 + t2 * 0.0208351))));
    // The octant of a scattered direction is a coin toss: no branches. The angle in the
    // first quadrant, then in the upper half, then signed as y.
    const double first = pi / 4 + std::copysign(pi / 4 - a, ay - ax);
    const double upper = pi / 2 - std::copysign(pi / 2 - first, x);
    const double u = (std::copysign(upper, y) + pi) * (bins / (2 * pi));
    const double margin = 2e-5 / (2 * pi) * bins;
    if (std::abs(u - double(int(u + 0.5))) > margin) return std::min(bins - 1, int(u));
    return exact_azimuth_bin(dx, dy, bins);
}

int theta_bin(float dz, int bins) {
    const double u = (std::asin(std::clamp(double(dz), -1.0, 1.0)) + std::numbers::pi / 2)
                     / std::numbers::pi;
    return std::min(bins - 1, std::max(0, int(u * bins)));
}

}  // namespace loom::sim2d
