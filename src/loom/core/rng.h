#pragma once

#include <cstdint>

#include <pcg_random.hpp>

namespace loom {

/// \brief A PCG32 random number generator for one unit of work.
///
/// Every independent unit (a packing configuration, an image tile, a batch of samples)
/// constructs its own Rng from (seed, unit index); both are hashed with SplitMix64 so
/// that neighbouring units get unrelated state and stream. A result computed from these
/// streams is a function of the seed alone, whatever the thread count.
class Rng {
public:
    Rng(std::uint64_t seed, std::uint64_t unit)
        : m_pcg(splitmix64(seed),
                splitmix64(unit ^ splitmix64(seed + 0x632be59bd9b4e019u))) {}

    std::uint32_t next_u32() { return m_pcg(); }

    /// Uniform in [0, 1), 24 random bits.
    float uniform_float() { return float(next_u32() >> 8) * 0x1p-24f; }

    /// Uniform in [0, 1), 53 random bits.
    double uniform_double() {
        std::uint64_t bits = (std::uint64_t(next_u32()) << 21) ^ (next_u32() >> 11);
        return double(bits) * 0x1p-53;
    }

    /// Uniform in [0, 1) in the precision of T (float or double).
    template <typename T>
    T uniform() {
        if constexpr (sizeof(T) == sizeof(float))
            return uniform_float();
        else
            return T(uniform_double());
    }

    /// Uniform integer in [0, n), unbiased.
    std::uint32_t uniform_below(std::uint32_t n) { return m_pcg(n); }

    static constexpr std::uint64_t splitmix64(std::uint64_t x) {
        x += 0x9e3779b97f4a7c15u;
        x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9u;
        x = (x ^ (x >> 27)) * 0x94d049bb133111ebu;
        return x ^ (x >> 31);
    }

private:
    pcg32 m_pcg;
};

}  // namespace loom
