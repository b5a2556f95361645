#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace loom {

/// \brief A PCG32 random number generator (O'Neill 2014, "PCG: A family of simple fast
/// space-efficient statistically good algorithms for random number generation": a
/// 64-bit LCG with the XSH-RR output; the same numbers as pcg_random.hpp's pcg32) for
/// one unit of work.
///
/// Every independent unit (a packing configuration, an image tile, a batch of samples)
/// constructs its own Rng from (seed, unit index); both are hashed with SplitMix64 so
/// that neighbouring units get unrelated state and stream. A result computed from these
/// streams is a function of the seed alone, whatever the thread count.
class Rng {
public:
    Rng(std::uint64_t seed, std::uint64_t unit)
        : m_inc(splitmix64(unit ^ splitmix64(seed + 0x632be59bd9b4e019u)) << 1 | 1),
          m_state(step(splitmix64(seed) + m_inc)) {}

    std::uint32_t next_u32() {
        const std::uint64_t old = m_state;
        m_state = step(old);
        return output(old);
    }

    /// The next out.size() numbers of the stream, exactly as next_u32() would give them
    /// one by one, in four interleaved chains (each state advanced four steps at a time),
    /// so that consecutive numbers do not wait on each other.
    void fill(std::span<std::uint32_t> out);

    /// Uniform in [0, 1), 24 random bits.
    float uniform_float() { return float(next_u32() >> 8) * 0x1p-24f; }

    /// Uniform in [0, 1), 53 random bits.
    double uniform_double() {
        const std::uint32_t hi = next_u32();
        return to_double(hi, next_u32());
    }

    /// uniform_double() of two consecutive numbers \p hi, \p lo of a stream.
    static double to_double(std::uint32_t hi, std::uint32_t lo) {
        const std::uint64_t bits = (std::uint64_t(hi) << 21) ^ (lo >> 11);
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

    /// Uniform integer in [0, n), n > 0, unbiased (rejection below 2^32 mod n).
    std::uint32_t uniform_below(std::uint32_t n) {
        const std::uint32_t threshold = (0u - n) % n;
        for (;;)
            if (const std::uint32_t r = next_u32(); r >= threshold) return r % n;
    }

    static constexpr std::uint64_t splitmix64(std::uint64_t x) {
        x += 0x9e3779b97f4a7c15u;
        x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9u;
        x = (x ^ (x >> 27)) * 0x94d049bb133111ebu;
        return x ^ (x >> 31);
    }

private:
    static constexpr std::uint64_t k_multiplier = 6364136223846793005u;

    std::uint64_t step(std::uint64_t s) const { return s * k_multiplier + m_inc; }

    static std::uint32_t output(std::uint64_t s) {
        const auto x = std::uint32_t(((s >> 18) ^ s) >> 27);
        const unsigned rot = unsigned(s >> 59);
        return (x >> rot) | (x << ((32 - rot) & 31));
    }

    std::uint64_t m_inc;  ///< odd: the stream
    std::uint64_t m_state;
};

}  // namespace loom
