#pragma once

// "did you mean ...?" for a misspelt word: a scenario key, an enum value, a
// command-line flag. One rule for every caller (the scenario parser, the CLI).

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace rendezvous {

/// Edit distance between a and b: insertions, deletions, substitutions and swaps
/// of two adjacent characters each cost 1 (optimal string alignment distance).
std::size_t edit_distance(std::string_view a, std::string_view b);

/// The candidate closest to `word` when it is close enough to be a typo of it:
/// distance at most max(1, length / 3) of the shorter of the two (so "kc" finds
/// "k_c", "durration" finds "duration", "colour" finds nothing among the
/// top-level keys). Ties go to the earlier candidate. nullopt when none is close
/// or `word` is itself a candidate.
std::optional<std::string> closest_match(std::string_view word,
                                         const std::vector<std::string>& candidates);

/// "; did you mean k_c?" or "" (for appending to an "unknown ..." message).
std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates);

}  // namespace rendezvous
