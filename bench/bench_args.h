#pragma once

// The command line of the plain benchmark programs (render_hairball, render_fabric,
// invert_roundtrip): `--name VALUE` flags and --help.

#include <cstdio>
#include <cstdlib>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace loom::bench {

/// A flag that takes a value; \p set stores it (and may throw std::exception for a bad
/// one, std::stoi's errors among them).
struct Flag {
    const char* name;
    std::function<void(const std::string&)> set;
};

/// \brief Reads argv: `--help` or `-h` prints \p usage and exits 0; an unknown flag, a
/// flag without its value or a value \p set refuses prints one `PROGRAM: error: ...`
/// line and \p usage to standard error and exits 2. Nothing runs before the flags are
/// all read.
inline void parse_flags(int argc, char** argv, const char* usage,
                        const std::vector<Flag>& flags) {
    const auto fail = [&](const std::string& what) {
        std::fprintf(stderr, "%s: error: %s\n%s", argv[0], what.c_str(), usage);
        std::exit(2);
    };
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--help" || arg == "-h") {
            std::fputs(usage, stdout);
            std::exit(0);
        }
        const Flag* flag = nullptr;
        for (const Flag& f : flags)
            if (arg == f.name) flag = &f;
        if (!flag) fail("unknown argument '" + arg + "'");
        if (i + 1 >= argc) fail(arg + " needs a value");
        try {
            flag->set(argv[++i]);
        } catch (const std::exception&) {
            fail("bad value '" + std::string(argv[i]) + "' for " + arg);
        }
    }
}

/// \p text as an int, all of it, or std::invalid_argument.
inline int to_int(const std::string& text) {
    std::size_t used = 0;
    const int v = std::stoi(text, &used);
    if (used != text.size()) throw std::invalid_argument(text);
    return v;
}

/// \p text as a double, all of it, or std::invalid_argument.
inline double to_double(const std::string& text) {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used != text.size()) throw std::invalid_argument(text);
    return v;
}

/// A Flag's setter storing its value, parsed whole, into \p v.
inline std::function<void(const std::string&)> into(int& v) {
    return [&v](const std::string& s) { v = to_int(s); };
}
inline std::function<void(const std::string&)> into(double& v) {
    return [&v](const std::string& s) { v = to_double(s); };
}
inline std::function<void(const std::string&)> into(std::string& v) {
    return [&v](const std::string& s) { v = s; };
}

}  // namespace loom::bench
