#pragma once

#include <stdexcept>
#include <string>

namespace loom {

/// \brief An error caused by what the user gave Loom: a file, a flag, a parameter value.
///
/// It carries two parts that the command line joins into its single error line
/// `loom: error: <what> (<where>)`, exiting with code 2:
///
/// \param what  What is wrong and what was expected ("beta_m = 1.5 is outside [0.01,
/// 1]"). \param where The file and place, or the object, it was found in ("scene.xml:12",
///              "chiang fiber"). May be empty.
///
/// Internal invariants are not Errors: they are LOOM_DCHECKs.
class Error : public std::runtime_error {
public:
    explicit Error(std::string what, std::string where = {});

    /// Both parts joined, "what (where)", whole: what() holds the same text as a C
    /// string, which ends early if the input put a NUL into it.
    std::string text() const;
    /// The "what" part alone.
    const std::string& message() const noexcept { return m_message; }
    const std::string& where() const noexcept { return m_where; }

private:
    std::string m_message;
    std::string m_where;
};

/// Throws an Error unless \p condition holds; for validating user-supplied values.
inline void require(bool condition, const std::string& what,
                    const std::string& where = {}) {
    if (!condition) throw Error(what, where);
}

namespace detail {
[[noreturn]] void dcheck_failed(const char* expr, const char* file, int line);
}  // namespace detail

}  // namespace loom

/// Checks an internal invariant in debug builds; compiled out under NDEBUG (hot paths).
#ifdef NDEBUG
#define LOOM_DCHECK(expr) static_cast<void>(0)
#else
#define LOOM_DCHECK(expr)          \
    ((expr) ? static_cast<void>(0) \
            : ::loom::detail::dcheck_failed(#expr, __FILE__, __LINE__))
#endif
