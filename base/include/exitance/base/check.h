#pragma once
/// Checks of the program's own invariants (not of input: bad input is scene::InputError).
/// EXITANCE_CHECK is always on and must be cheap (a comparison, a count). EXITANCE_EXPENSIVE_CHECK
/// walks whole arrays (NaN scans, row sums) and runs only in builds configured with
/// -DEXITANCE_EXPENSIVE_CHECKS=ON (the sanitizer build of scripts/sanitize.sh). A failed check
/// throws InternalError naming the source line and the broken invariant; the command line
/// reports it with exit status 1.

#include <stdexcept>
#include <string>

namespace exitance {

/// An invariant of the program broke: a bug, never the user's input.
class InternalError : public std::logic_error {
public:
    using std::logic_error::logic_error;
};

[[noreturn]] inline void check_failed(const char* file, int line, const std::string& what) {
    throw InternalError(std::string("internal error at ") + file + ":" + std::to_string(line) +
                        ": " + what);
}

}  // namespace exitance

/// Throws InternalError with `what` (a std::string or string literal) unless `condition` holds.
#define EXITANCE_CHECK(condition, what)                                       \
    do {                                                                      \
        if (!(condition)) ::exitance::check_failed(__FILE__, __LINE__, what); \
    } while (0)

#if defined(EXITANCE_EXPENSIVE_CHECKS)
inline constexpr bool kExitanceExpensiveChecks = true;
#define EXITANCE_EXPENSIVE_CHECK(condition, what) EXITANCE_CHECK(condition, what)
#else
inline constexpr bool kExitanceExpensiveChecks = false;
/// Type-checked (so what it names counts as used) but never evaluated.
#define EXITANCE_EXPENSIVE_CHECK(condition, what) \
    do {                                          \
        if (false) {                              \
            static_cast<void>(condition);         \
            static_cast<void>(what);              \
        }                                         \
    } while (0)
#endif
