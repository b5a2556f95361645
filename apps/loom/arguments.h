#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <loom/math/spectrum.h>
#include <loom/yarn/weave_draft.h>

namespace loom::app {

/// "a" or "a,b,c,..." -> the numbers, each finite; throws Error naming \p flag for
/// anything else (NaN and infinities included).
std::vector<double> parse_list(const std::string& text, const std::string& flag);

/// One value (grey) or R,G,B.
RGB parse_rgb(const std::string& text, const std::string& flag);

/// "N" (ends and picks alike) or "ENDS,PICKS": threads per cm, each in [0.1, 1000];
/// throws Error naming --density otherwise.
yarn::Density parse_density(const std::string& text);

/// \brief CLI11 check for a real-valued option: a finite number. NaN, infinities and
/// values beyond double's range are refused (the library checks the value's own range).
CLI::Validator finite_number();

/// \brief CLI11 check for an integer option: a decimal integer in [\p min, \p max].
/// Refuses what CLI11 alone would wrap or saturate ("-1" for an unsigned count, a value
/// beyond the type's range) and octal or hexadecimal spellings.
CLI::Validator integer_in(std::int64_t min, std::int64_t max);

/// The largest int, the upper end of integer_in for an int option whose own range the
/// library checks.
constexpr std::int64_t k_int_max = std::numeric_limits<int>::max();

/// \brief CLI11 check for a seed: a decimal integer in [0, 2^64 - 1] (a negative or
/// larger one is an error, not wrapped or saturated).
CLI::Validator seed_value();

}  // namespace loom::app
