#pragma once
// The strict YAML reading shared by every articover file format (world files, sweep specs):
// mappings whose duplicate and unknown keys are errors, typed values with the element path and
// the line in every message, numbers by the one strict parser (numbers.h).
#include <yaml-cpp/yaml.h>

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "articover/core/error.h"

namespace articover {

/// 1-based line of a node in its file, 0 when unknown.
int YamlLine(const YAML::Node& n);

/// " (line N)", or "" for line 0.
std::string LineSuffix(int line);

/// What a node is, for messages: "'text'", "a list", "a mapping", "nothing".
std::string DescribeYaml(const YAML::Node& n);

// A YAML mapping read strictly: duplicate keys are rejected up front, every key must be taken
// by a Get*/Child call before Finish(), which rejects the rest as unknown.
class StrictYamlMap {
 public:
  StrictYamlMap(const YAML::Node& node, std::string path, const std::string& file)
      : node_(node), path_(std::move(path)), file_(file) {
    if (!node.IsMap()) {
      Fail(path_, "expected a mapping, got " + DescribeYaml(node), node);
    }
    for (auto it = node.begin(); it != node.end(); ++it) {
      if (!it->first.IsScalar()) Fail(path_, "keys must be plain names", it->first);
      const std::string key = it->first.Scalar();
      if (values_.count(key)) Fail(Key(key), "duplicate key", it->first);
      values_.emplace(key, it->second);
      lines_[key] = YamlLine(it->first);
      order_.push_back(key);
    }
  }

  [[noreturn]] void Fail(const std::string& element, const std::string& problem,
                         const YAML::Node& at) const {
    throw InputError(file_, element, problem + LineSuffix(YamlLine(at)));
  }
  [[noreturn]] void FailKey(const std::string& key, const std::string& problem) const {
    auto it = values_.find(key);
    throw InputError(
        file_, Key(key),
        problem + LineSuffix(it != values_.end() ? YamlLine(it->second) : YamlLine(node_)));
  }

  std::string Key(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  const std::string& path() const { return path_; }
  const std::string& file() const { return file_; }
  bool Has(const std::string& key) const { return values_.count(key) > 0; }

  std::optional<YAML::Node> Take(const std::string& key) {
    auto it = values_.find(key);
    if (it == values_.end()) return std::nullopt;
    used_.insert(key);
    return it->second;
  }

  double Number(const std::string& key, double fallback) {
    auto n = Take(key);
    return n ? ToNumber(*n, Key(key)) : fallback;
  }
  std::optional<double> OptNumber(const std::string& key) {
    auto n = Take(key);
    if (!n) return std::nullopt;
    return ToNumber(*n, Key(key));
  }
  int Integer(const std::string& key, int fallback) {
    auto n = Take(key);
    if (!n) return fallback;
    if (!n->IsScalar()) Fail(Key(key), "expected an integer, got " + DescribeYaml(*n), *n);
    try {
      return n->as<int>();
    } catch (const YAML::Exception&) {
      Fail(Key(key), "expected an integer, got " + DescribeYaml(*n), *n);
    }
  }
  std::string String(const std::string& key, const std::string& fallback) {
    auto n = Take(key);
    if (!n) return fallback;
    if (!n->IsScalar()) Fail(Key(key), "expected a string, got " + DescribeYaml(*n), *n);
    return n->Scalar();
  }
  std::string RequiredString(const std::string& key) {
    if (!Has(key)) Fail(Key(key), "missing required key", node_);
    const std::string s = String(key, "");
    if (s.empty()) FailKey(key, "must not be empty");
    return s;
  }
  std::vector<double> Vector(const std::string& key, size_t n, std::vector<double> fallback) {
    auto v = Take(key);
    if (!v) return fallback;
    return ToVector(*v, n, Key(key));
  }
  std::vector<std::string> Strings(const std::string& key) {
    auto v = Take(key);
    std::vector<std::string> out;
    if (!v) return out;
    if (!v->IsSequence()) Fail(Key(key), "expected a list of strings, got " + DescribeYaml(*v), *v);
    for (size_t i = 0; i < v->size(); ++i) {
      const YAML::Node item = (*v)[i];
      if (!item.IsScalar()) {
        Fail(Key(key) + "[" + std::to_string(i) + "]",
             "expected a string, got " + DescribeYaml(item), item);
      }
      out.push_back(item.Scalar());
    }
    return out;
  }
  std::optional<StrictYamlMap> Child(const std::string& key) {
    auto n = Take(key);
    if (!n) return std::nullopt;
    return StrictYamlMap(*n, Key(key), file_);
  }
  // A list under `key`; returns the items (each checked by the caller).
  std::vector<YAML::Node> List(const std::string& key) {
    auto n = Take(key);
    std::vector<YAML::Node> out;
    if (!n) return out;
    if (n->IsNull()) return out;
    if (!n->IsSequence()) Fail(Key(key), "expected a list, got " + DescribeYaml(*n), *n);
    for (size_t i = 0; i < n->size(); ++i) out.push_back((*n)[i]);
    return out;
  }

  // Rejects unknown keys before any of them is read (a typo is reported before a long load),
  // with the closest known key and the list of known keys.
  void RejectUnknown(const std::vector<std::string>& known) const;

  /// The keys in file order and the value of one of them (without marking it used).
  const std::vector<std::string>& keys() const { return order_; }
  const YAML::Node& at(const std::string& key) const { return values_.at(key); }

  void Finish() const {
    for (const std::string& key : order_) {
      if (!used_.count(key)) {
        throw InputError(file_, Key(key), "unknown key" + LineSuffix(lines_.at(key)));
      }
    }
  }

  // A finite number by the strict parser; YAML's .inf and .nan are named as not finite.
  double ToNumber(const YAML::Node& n, const std::string& element) const;
  std::vector<double> ToVector(const YAML::Node& v, size_t n, const std::string& element) const {
    if (!v.IsSequence() || v.size() != n) {
      Fail(element, "expected a list of " + std::to_string(n) + " numbers, got " + DescribeYaml(v),
           v);
    }
    std::vector<double> out;
    for (size_t i = 0; i < n; ++i)
      out.push_back(ToNumber(v[i], element + "[" + std::to_string(i) + "]"));
    return out;
  }

 private:
  YAML::Node node_;
  std::string path_;
  std::string file_;
  std::map<std::string, YAML::Node> values_;
  std::map<std::string, int> lines_;
  std::vector<std::string> order_;
  std::set<std::string> used_;
};

}  // namespace articover
