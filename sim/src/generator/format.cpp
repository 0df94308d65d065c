#include "format.h"

#include <cstdio>

namespace articover::gen {

std::string Fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.6f", v);
  std::string s = buf;
  if (s.find('.') != std::string::npos) {
    while (!s.empty() && s.back() == '0') s.pop_back();
    if (!s.empty() && s.back() == '.') s.pop_back();
  }
  if (s == "-0" || s.empty() || s == "-") return "0";
  return s;
}

std::string Fv(const std::vector<double>& v) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) {
    if (i) s += ' ';
    s += Fmt(v[i]);
  }
  return s;
}

std::string Fv(const V3& v) { return Fv(std::vector<double>{v[0], v[1], v[2]}); }

std::string Yf(double v) {
  std::string s = Fmt(v);
  return (s.find('.') != std::string::npos || s.find('e') != std::string::npos) ? s : s + ".0";
}

std::string Yv(const std::vector<double>& v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) {
    if (i) s += ", ";
    s += Yf(v[i]);
  }
  return s + "]";
}

std::string Yv(const V3& v) { return Yv(std::vector<double>{v[0], v[1], v[2]}); }

}  // namespace articover::gen
