#pragma once
// Strict, locale-independent number parsing for every text articover reads (command-line
// options, `--set` values, YAML scalars, URDF attributes, CSV cells): the whole text must be one
// finite number. One definition, so that "1e-3" or " 2" means the same in every file format.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace articover {

/// A finite decimal number filling the whole text (leading blanks and a leading '+' allowed);
/// nullopt for anything else: empty text, trailing characters, inf, nan, overflow.
std::optional<double> ParseFinite(std::string_view text);

/// ParseFinite or InputError(file, element, "'TEXT' is not a number"); a non-finite number reads
/// "must be finite, got 'TEXT'".
double ParseNumber(const std::string& text, const std::string& file, const std::string& element);

/// `count` finite numbers separated by blanks (URDF's "x y z"); InputError naming the element
/// and the text otherwise.
std::vector<double> ParseBlankSeparated(std::string_view text, size_t count,
                                        const std::string& file, const std::string& element);

}  // namespace articover
