#include "articover/core/numbers.h"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <string>

#include "articover/core/error.h"

namespace articover {

namespace {

bool IsBlank(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
}

// The number at the start of `text` (std::from_chars: no locale), with the characters it used;
// a leading '+' is accepted as strtod accepts it.
std::optional<double> Leading(std::string_view text, size_t& used) {
  size_t i = 0;
  while (i < text.size() && IsBlank(text[i])) ++i;
  if (i < text.size() && text[i] == '+') {
    ++i;
    if (i < text.size() && (text[i] == '-' || text[i] == '+')) return std::nullopt;
  }
  double v = 0.0;
  const auto [end, ec] = std::from_chars(text.data() + i, text.data() + text.size(), v);
  if (ec == std::errc::invalid_argument || end == text.data() + i) return std::nullopt;
  used = size_t(end - text.data());
  if (ec == std::errc::result_out_of_range) {
    // Overflow or underflow: strtod tells which (HUGE_VAL, or a value that rounds to 0).
    return std::strtod(std::string(text.substr(i, used - i)).c_str(), nullptr);
  }
  return v;
}

}  // namespace

std::optional<double> ParseFinite(std::string_view text) {
  size_t used = 0;
  const std::optional<double> v = Leading(text, used);
  if (!v || used != text.size() || !std::isfinite(*v)) return std::nullopt;
  return v;
}

double ParseNumber(const std::string& text, const std::string& file, const std::string& element) {
  size_t used = 0;
  const std::optional<double> v = Leading(text, used);
  if (!v || used != text.size()) throw InputError(file, element, "'" + text + "' is not a number");
  if (!std::isfinite(*v)) throw InputError(file, element, "must be finite, got '" + text + "'");
  return *v;
}

std::vector<double> ParseBlankSeparated(std::string_view text, size_t count,
                                        const std::string& file, const std::string& element) {
  std::vector<double> v;
  size_t i = 0;
  while (true) {
    while (i < text.size() && IsBlank(text[i])) ++i;
    if (i == text.size()) break;
    size_t j = i;
    while (j < text.size() && !IsBlank(text[j])) ++j;
    const std::string_view item = text.substr(i, j - i);
    size_t used = 0;
    const std::optional<double> d = Leading(item, used);
    if (!d || used != item.size()) {
      throw InputError(file, element, "not a list of numbers: '" + std::string(text) + "'");
    }
    if (!std::isfinite(*d)) {
      throw InputError(file, element, "NaN or infinite value in '" + std::string(text) + "'");
    }
    v.push_back(*d);
    i = j;
  }
  if (v.size() != count) {
    throw InputError(file, element,
                     "expected " + std::to_string(count) + " numbers, got " +
                         std::to_string(v.size()) + " in '" + std::string(text) + "'");
  }
  return v;
}

}  // namespace articover
