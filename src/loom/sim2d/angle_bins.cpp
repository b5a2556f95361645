#include <algorithm>
#include <cmath>
#include <numbers>

#include <loom/sim2d/angle_bins.h>
#include <loom/sim2d/lane_tracer.h>

namespace loom::sim2d {

int exact_azimuth_bin(float dx, float dy, int bins) {
    const double u =
        (std::atan2(double(dy), double(dx)) + std::numbers::pi) / (2 * std::numbers::pi);
    return std::min(bins - 1, std::max(0, int(u * bins)));
}

void azimuth_bins(const float* dx, const float* dy, std::size_t n, int bins,
                  std::int32_t* out) {
    if (LaneTracer::uses_avx2())
        lanes::azimuth_bins_avx2(dx, dy, n, bins, out);
    else
        lanes::azimuth_bins_generic(dx, dy, n, bins, out);
}

int theta_bin(float dz, int bins) {
    const double u = (std::asin(std::clamp(double(dz), -1.0, 1.0)) + std::numbers::pi / 2)
                     / std::numbers::pi;
    return std::min(bins - 1, std::max(0, int(u * bins)));
}

}  // namespace loom::sim2d
