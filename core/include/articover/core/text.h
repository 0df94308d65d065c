#pragma once
// Suggestions for mistyped names in error messages ("unknown key 'horizn' (did you mean
// horizon?)"): one rule for every file format and option.
#include <string>
#include <vector>

namespace articover {

/// Levenshtein distance (insertions, deletions, substitutions, each costing 1).
size_t EditDistance(const std::string& a, const std::string& b);

/// The known word closest to `word` (edit distance), or "" when none is reasonably close.
std::string DidYouMean(const std::string& word, const std::vector<std::string>& known);

/// "a, b, c".
std::string JoinComma(const std::vector<std::string>& words);

}  // namespace articover
