#include <loom/core/rng.h>

namespace loom {

void Rng::fill(std::span<std::uint32_t> out) {
    // Four steps of s -> a s + c are s -> a^4 s + c (a^3 + a^2 + a + 1).
    constexpr std::uint64_t a = k_multiplier, a2 = a * a, a3 = a2 * a, a4 = a2 * a2;
    const std::uint64_t c = m_inc, c4 = c * (a3 + a2 + a + 1);
    std::uint64_t s0 = m_state, s1 = step(s0), s2 = step(s1), s3 = step(s2);
    std::size_t j = 0;
    for (; j + 4 <= out.size(); j += 4) {
        out[j] = output(s0), out[j + 1] = output(s1);
        out[j + 2] = output(s2), out[j + 3] = output(s3);
        s0 = s0 * a4 + c4, s1 = s1 * a4 + c4, s2 = s2 * a4 + c4, s3 = s3 * a4 + c4;
    }
    m_state = s0;
    for (; j < out.size(); ++j) out[j] = next_u32();
}

}  // namespace loom
