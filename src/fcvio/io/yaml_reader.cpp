#include "fcvio/io/yaml_reader.hpp"

#include <cmath>
#include <type_traits>
#include <vector>

#include "fcvio/io/format.hpp"

namespace fcvio::io {

std::string lineSuffix(const YAML::Node& node) {
  if (!node.IsDefined()) return "";
  const YAML::Mark mark = node.Mark();
  if (mark.line < 0) return "";
  return ":" + std::to_string(mark.line + 1);
}

YAML::Node parseYamlText(const std::string& text, const std::string& source) {
  try {
    // YAML::Load would read the first document only: "{}" followed by keys
    // parses as two documents, and the keys, typos included, were ignored.
    std::vector<YAML::Node> docs = YAML::LoadAll(text);
    if (docs.size() > 1) {
      throw Error(source + lineSuffix(docs[1]) + ": a second YAML document starts here (the file holds " +
                  std::to_string(docs.size()) +
                  "); one is expected: a flow map such as '{}' ends the first, and nothing after it would be read");
    }
    return docs.empty() ? YAML::Node() : docs.front();
  } catch (const YAML::Exception& e) {
    const std::string line = e.mark.line >= 0 ? ":" + std::to_string(e.mark.line + 1) : "";
    throw Error(source + line + ": YAML syntax error: " + e.msg);
  }
}

namespace {
std::string describeNode(const YAML::Node& n) {
  if (n.IsNull()) return "nothing";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a map";
  return "'" + n.Scalar() + "'";
}
}  // namespace

YamlSection::YamlSection(YAML::Node node, std::string path, std::string source)
    : node_(std::move(node)), path_(std::move(path)), source_(std::move(source)) {
  const std::string where = path_.empty() ? "<root>" : path_;
  if (node_.IsDefined() && !node_.IsNull() && !node_.IsMap()) {
    throw Error(source_ + lineSuffix(node_) + ": key '" + where + "' must be a map of keys, got " +
                describeNode(node_));
  }
  if (!node_.IsDefined() || !node_.IsMap()) return;
  std::set<std::string> seen;
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar()) {
      throw Error(source_ + lineSuffix(kv.first) + ": in '" + where + "': keys must be plain names");
    }
    const std::string key = kv.first.Scalar();
    if (!seen.insert(key).second) {
      throw Error(source_ + lineSuffix(kv.first) + ": duplicate key '" + fullKey(key) + "'");
    }
  }
}

std::string YamlSection::fullKey(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

void YamlSection::fail(const std::string& key, const std::string& what) const {
  YAML::Node n = has(key) ? node_[key] : node_;
  throw Error(source_ + lineSuffix(n) + ": key '" + fullKey(key) + "': " + what);
}

bool YamlSection::has(const std::string& key) const {
  return node_.IsDefined() && node_.IsMap() && node_[key].IsDefined();
}

template <class T>
std::optional<T> YamlSection::scalar(const std::string& key, const std::string& expected) {
  if (!has(key)) return std::nullopt;
  used_.insert(key);
  const YAML::Node n = node_[key];
  // yaml-cpp 0.7 rejects "-1" for unsigned types itself; older versions wrap it around.
  const bool negative_unsigned = std::is_same_v<T, std::uint64_t> && n.IsScalar() && n.Scalar().rfind('-', 0) == 0;
  T v{};
  if (!n.IsScalar() || negative_unsigned || !YAML::convert<T>::decode(n, v)) {
    fail(key, "expected " + expected + ", got " + describeNode(n));
  }
  return v;
}

void YamlSection::read(const std::string& key, double& value, double min, double max) {
  const std::optional<double> v = scalar<double>(key, "a number");
  if (!v) return;
  if (!std::isfinite(*v)) fail(key, "must be finite, got " + describeNode(node_[key]));
  if (*v < min || *v > max) fail(key, "value " + formatDouble(*v) + " outside " + rangeText(min, max));
  value = *v;
}

void YamlSection::read(const std::string& key, std::int64_t& value, std::int64_t min, std::int64_t max) {
  const std::optional<std::int64_t> v = scalar<std::int64_t>(key, "an integer");
  if (!v) return;
  if (*v < min || *v > max) fail(key, "value " + std::to_string(*v) + " outside " + rangeText(min, max));
  value = *v;
}

void YamlSection::read(const std::string& key, int& value, int min, int max) {
  std::int64_t v = value;
  read(key, v, min, max);
  value = static_cast<int>(v);
}

void YamlSection::read(const std::string& key, std::uint64_t& value) {
  if (const auto v = scalar<std::uint64_t>(key, "a non-negative integer")) value = *v;
}

void YamlSection::read(const std::string& key, bool& value) {
  if (const auto v = scalar<bool>(key, "true or false")) value = *v;
}

void YamlSection::read(const std::string& key, std::string& value, const std::vector<std::string>& allowed) {
  const std::optional<std::string> s = scalar<std::string>(key, "a string");
  if (!s) return;
  if (!allowed.empty()) {
    bool ok = false;
    std::string list;
    for (const auto& a : allowed) {
      ok = ok || a == *s;
      list += (list.empty() ? "" : ", ") + a;
    }
    if (!ok) fail(key, "'" + *s + "' is not one of: " + list);
  }
  value = *s;
}

bool YamlSection::readList(const std::string& key, std::vector<double>& values, int expected_size) {
  if (!has(key)) return false;
  used_.insert(key);
  const YAML::Node n = node_[key];
  if (!n.IsSequence()) fail(key, "expected a list of numbers, got " + describeNode(n));
  if (expected_size >= 0 && static_cast<int>(n.size()) != expected_size) {
    fail(key, "expected " + std::to_string(expected_size) + " numbers (row-major), got " + std::to_string(n.size()));
  }
  std::vector<double> out;
  out.reserve(n.size());
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string where = "element " + std::to_string(i) + " ";
    double v = 0.0;
    if (!n[i].IsScalar() || !YAML::convert<double>::decode(n[i], v)) {
      fail(key, where + "is not a number, got " + describeNode(n[i]));
    }
    if (!std::isfinite(v)) fail(key, where + "must be finite");
    out.push_back(v);
  }
  values = std::move(out);
  return true;
}

YamlSection YamlSection::section(const std::string& key) {
  if (!has(key)) return YamlSection(YAML::Node(), fullKey(key), source_);
  used_.insert(key);
  const YAML::Node n = node_[key];
  if (!n.IsMap() && !n.IsNull()) fail(key, "expected a map of keys, got " + describeNode(n));
  return YamlSection(n, fullKey(key), source_);
}

YAML::Node YamlSection::list(const std::string& key) {
  if (!has(key)) return YAML::Node(YAML::NodeType::Undefined);
  used_.insert(key);
  if (!node_[key].IsSequence()) fail(key, "expected a list (- item per element)");
  return node_[key];
}

void YamlSection::finish() const {
  if (!node_.IsDefined() || !node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string key = kv.first.Scalar();
    if (used_.count(key) == 0) { throw Error(source_ + lineSuffix(kv.first) + ": unknown key '" + fullKey(key) + "'"); }
  }
}

}  // namespace fcvio::io
