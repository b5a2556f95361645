#include <algorithm>

#include <loom/core/error.h>
#include <loom/sim2d/lane_tracer.h>
#include <loom/sim2d/ray_tally.h>

namespace loom::sim2d {

namespace {

constexpr std::size_t k_lanes = lanes::width;

}  // namespace

WeightSums::WeightSums(std::span<const double> sigma_a, std::size_t rows)
    : m_sigma((sigma_a.size() + k_lanes - 1) / k_lanes * k_lanes, 0.0f),
      m_stride(m_sigma.size()),
      m_sums(rows * m_stride, 0) {
    LOOM_DCHECK(!sigma_a.empty());
    for (std::size_t s = 0; s < sigma_a.size(); ++s) m_sigma[s] = float(sigma_a[s]);
}

void WeightSums::add(std::span<const std::int32_t> rows, std::span<const float> lengths) {
    LOOM_DCHECK(rows.size() == lengths.size());
    LOOM_DCHECK(std::all_of(rows.begin(), rows.end(), [&](std::int32_t r) {
        return r < 0 || std::size_t(r) < this->rows();
    }));
    const auto kernel =
        LaneTracer::uses_avx2() ? lanes::add_weights_avx2 : lanes::add_weights_generic;
    kernel(m_sigma.data(), m_stride / k_lanes, rows.data(), lengths.data(), rows.size(),
           m_sums.data());
}

}  // namespace loom::sim2d
