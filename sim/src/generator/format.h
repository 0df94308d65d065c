#pragma once
// Fixed-precision number formatting of the written worlds: the same doubles give the same bytes
// on every platform (six decimals, trailing zeros dropped; YAML doubles keep a decimal point so
// no loader reads them as integers).
#include <string>
#include <vector>

#include "model.h"

namespace articover::gen {

std::string Fmt(double v);
std::string Fv(const std::vector<double>& v);  // space separated
std::string Fv(const V3& v);
std::string Yf(double v);
std::string Yv(const std::vector<double>& v);  // [a, b, c]
std::string Yv(const V3& v);

}  // namespace articover::gen
