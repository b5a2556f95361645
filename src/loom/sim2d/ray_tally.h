#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace loom::sim2d {

/// \brief Per-row sums of traced rays' weights exp(-sigma_a L), one for each of a run's
/// sigma_a, in fixed point: integer sums are exact and associative, so sums of the same
/// rays in any grouping (threads, shards) have the same bits.
///
/// add() takes a chunk of rays at once: per ray, the weights of 8 sigma_a in one 8-lane
/// exponential (lanes::add_weights_*; AVX2 with FMA where the CPU has them, like the lane
/// tracer), converted to fixed point and added to its row's 8 sums together.
class WeightSums {
public:
    /// The fixed point: this many units to a weight of 1.
    static constexpr double fixed_scale = 268435456.0;  // 2^28

    /// A weight w in [0, 1] in fixed point, rounded to nearest (as add() converts it).
    static std::uint64_t to_fixed(float w) {
        return std::uint64_t(std::int64_t(double(w) * fixed_scale + 0.5));
    }

    WeightSums(std::span<const double> sigma_a, std::size_t rows);

    /// For each ray j, adds exp(-sigma_a[s] lengths[j]) for every s to row rows[j]
    /// (none for rows[j] < 0). The exponential is within a few float ulps of exp's.
    void add(std::span<const std::int32_t> rows, std::span<const float> lengths);

    std::size_t rows() const { return m_sums.size() / m_stride; }

    /// The sum of the weights of sigma_a[s] in row \p row.
    std::uint64_t at(std::size_t row, std::size_t s) const {
        return m_sums[row * m_stride + s];
    }

private:
    std::vector<float> m_sigma;  ///< sigma_a, padded with zeros to a multiple of 8
    std::size_t m_stride;
    std::vector<std::uint64_t> m_sums;  ///< [row][sigma_a, padded]
};

namespace lanes {

void add_weights_avx2(const float* sigma, std::size_t groups, const std::int32_t* rows,
                      const float* lengths, std::size_t n, std::uint64_t* sums);
void add_weights_generic(const float* sigma, std::size_t groups, const std::int32_t* rows,
                         const float* lengths, std::size_t n, std::uint64_t* sums);

}  // namespace lanes

}  // namespace loom::sim2d
