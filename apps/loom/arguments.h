#pragma once

#include <string>
#include <vector>

#include <loom/math/spectrum.h>

namespace loom::app {

/// "a" or "a,b,c,..." -> the numbers; throws Error naming \p flag for anything else.
std::vector<double> parse_list(const std::string& text, const std::string& flag);

/// One value (grey) or R,G,B.
RGB parse_rgb(const std::string& text, const std::string& flag);

/// A Float as the shortest decimal that reads back to it (1.55, not 1.5499999523).
double shortest(Float x);

}  // namespace loom::app
