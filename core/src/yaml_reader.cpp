#include "articover/core/yaml_reader.h"

#include <algorithm>
#include <cctype>

#include "articover/core/numbers.h"
#include "articover/core/text.h"

namespace articover {

int YamlLine(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return m.line >= 0 ? m.line + 1 : 0;
}

std::string LineSuffix(int line) {
  return line > 0 ? " (line " + std::to_string(line) + ")" : std::string();
}

std::string DescribeYaml(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null:
      return "nothing";
    case YAML::NodeType::Scalar:
      return "'" + n.Scalar() + "'";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a mapping";
    default:
      return "an undefined value";
  }
}

void StrictYamlMap::RejectUnknown(const std::vector<std::string>& known) const {
  for (const std::string& key : order_) {
    if (std::find(known.begin(), known.end(), key) != known.end()) continue;
    const std::string near = DidYouMean(key, known);
    throw InputError(file_, Key(key),
                     "unknown key '" + key + "'" +
                         (near.empty() ? std::string() : " (did you mean " + near + "?)") +
                         "; known: " + JoinComma(known) + LineSuffix(lines_.at(key)));
  }
}

double StrictYamlMap::ToNumber(const YAML::Node& n, const std::string& element) const {
  if (!n.IsScalar()) Fail(element, "expected a number, got " + DescribeYaml(n), n);
  if (const std::optional<double> d = ParseFinite(n.Scalar())) return *d;
  std::string lower = n.Scalar();
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  lower.erase(0, lower.find_first_not_of("+-"));
  if (lower == ".inf" || lower == "inf" || lower == ".nan" || lower == "nan" ||
      lower == "infinity") {
    Fail(element, "must be finite, got " + DescribeYaml(n), n);
  }
  Fail(element, "expected a number, got " + DescribeYaml(n), n);
}

}  // namespace articover
