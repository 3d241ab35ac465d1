#pragma once
/// "Did you mean ...?" suggestions for misspelt keys and names (Levenshtein distance).

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace exitance::scene::detail {

/// Levenshtein edit distance (insertions, deletions, substitutions each cost 1).
[[nodiscard]] std::size_t edit_distance(std::string_view a, std::string_view b);

/// The candidate nearest to `word`, when it is close enough to be a plausible misspelling:
/// distance <= max(2, word.size() / 3), or else a candidate that `word` (3 or more characters)
/// begins. Ties go to the earlier candidate.
[[nodiscard]] std::optional<std::string> nearest(std::string_view word,
                                                 const std::vector<std::string>& candidates);

/// "; did you mean 'x'?" for the nearest candidate, or "" when none is close.
[[nodiscard]] std::string did_you_mean(std::string_view word,
                                       const std::vector<std::string>& candidates);

}  // namespace exitance::scene::detail
