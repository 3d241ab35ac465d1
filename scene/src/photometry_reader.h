#pragma once
/// What the IES (photometry_ies.cpp) and EULUMDAT (photometry_eulumdat.cpp) readers share:
/// reading and splitting the text, numbers, checked integers and angle lists, and the last step
/// that turns the planes a file gives into the full table (photometry.cpp).

#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "exitance/scene/photometry.h"
#include "exitance/scene/source_loc.h"
#include "toml_reader.h"

namespace exitance::scene::detail {

/// Angles in files are decimal degrees as typed: two that differ by less than this are one.
inline constexpr double kAngleEps = 1e-6;

/// The whole file; InputError at `at` ("cannot read <what> '<path>': ...") when it cannot be read.
std::string read_text(const std::filesystem::path& path, const SourceLoc& at,
                      std::string_view what);

/// Lines of a text file, without their ends (\n, \r\n or \r).
std::vector<std::string_view> split_lines(std::string_view text);

std::string_view trim(std::string_view s);

/// A whole-token decimal number ("1.5", "+2", "3e2"); nullopt when it is not one. NaN and
/// infinities parse (and are rejected by the caller with a better message).
std::optional<double> parse_double(std::string_view s);

/// The C planes a file gives, before expansion.
struct GivenPlanes {
    std::vector<double> c_deg;
    std::vector<std::vector<double>> rows;  ///< one per plane, cd per gamma angle
};

/// Expands the given planes to every C plane p.symmetry implies (0 to 360 inclusive) and
/// integrates the table's flux: the last step of both readers.
void finish(Photometry& p, const GivenPlanes& g);

/// What both readers check on top of their own number(): integers in a range, and angle lists
/// that increase strictly within bounds. Derived provides number(what), line() and fail().
template <class Derived>
class CheckedReader {
public:
    int integer(const std::string& what, int lo, int hi) {
        const double x = self().number(what);
        if (x != std::floor(x) || x < lo || x > hi) {
            self().fail(self().line(), fmt::format("{} must be an integer in [{}, {}], got {}",
                                                   what, lo, hi, format_number(x)));
        }
        return static_cast<int>(x);
    }

    /// Angles that must increase strictly and lie in [lo, hi].
    std::vector<double> angles(int n, const std::string& what, double lo, double hi) {
        std::vector<double> out;
        for (int k = 0; k < n; ++k) {
            const double a = self().number(fmt::format("{} {} of {}", what, k + 1, n));
            if (a < lo - kAngleEps || a > hi + kAngleEps) {
                self().fail(self().line(),
                            fmt::format("{} {} is {} degrees: must be in [{}, {}]", what, k + 1,
                                        format_number(a), format_number(lo), format_number(hi)));
            }
            if (!out.empty() && a <= out.back()) {
                self().fail(
                    self().line(),
                    fmt::format("{}s must increase: {} follows {} ({})", what, format_number(a),
                                format_number(out.back()), Derived::kCountHint));
            }
            out.push_back(a);
        }
        return out;
    }

private:
    Derived& self() { return static_cast<Derived&>(*this); }
};

}  // namespace exitance::scene::detail
