#pragma once
/// Warnings as a user reads them: a message repeated many times (an imported model whose
/// 27 160 faces name one missing material) is one line with its count, so the other
/// warnings stay in sight. `exitance ... --verbose` prints every instance.

#include <cstddef>
#include <string>
#include <unordered_map>
#include <vector>

namespace exitance {

/// Each distinct message once, in the order it first appears, followed by " (N times)"
/// where it appears N > 1 times.
inline std::vector<std::string> tally_warnings(const std::vector<std::string>& all) {
    std::vector<std::string> order;
    std::unordered_map<std::string, std::size_t> count;
    for (const std::string& w : all) {
        if (count[w]++ == 0) order.push_back(w);
    }
    for (std::string& w : order) {
        const std::size_t n = count[w];
        if (n > 1) w += " (" + std::to_string(n) + " times)";
    }
    return order;
}

}  // namespace exitance
