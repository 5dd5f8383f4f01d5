#pragma once
/// "Did you mean" suggestions for misspelt keys and names.
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace framesim::scenefile {

/// Levenshtein distance (insertions, deletions, substitutions, each cost 1) between `a` and `b`.
std::size_t edit_distance(std::string_view a, std::string_view b);

/// The candidate closest to `word` in edit distance, if it is close enough to be a plausible typo
/// (distance <= max(2, |word| / 2), ties to the first candidate); nothing otherwise.
std::optional<std::string> closest_match(std::string_view word, std::span<const std::string> candidates);

/// "; did you mean 'x'?" for the closest plausible candidate, or "" when there is none.
std::string did_you_mean(std::string_view word, std::span<const std::string> candidates);

} // namespace framesim::scenefile
