#include "fcvio/io/yaml_reader.hpp"

#include <cmath>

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
    return YAML::Load(text);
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

std::string YamlSection::fullKey(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

void YamlSection::fail(const std::string& key, const std::string& what) const {
  YAML::Node n = has(key) ? node_[key] : node_;
  throw Error(source_ + lineSuffix(n) + ": key '" + fullKey(key) + "': " + what);
}

bool YamlSection::has(const std::string& key) const {
  return node_.IsDefined() && node_.IsMap() && node_[key].IsDefined();
}

void YamlSection::read(const std::string& key, double& value, double min, double max) {
  if (!has(key)) return;
  used_.insert(key);
  const YAML::Node n = node_[key];
  if (!n.IsScalar()) fail(key, "expected a number, got " + describeNode(n));
  double v = 0.0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(key, "expected a number, got " + describeNode(n));
  }
  if (!std::isfinite(v)) fail(key, "must be finite, got " + describeNode(n));
  if (v < min || v > max) fail(key, "value " + formatDouble(v) + " outside " + rangeText(min, max));
  value = v;
}

void YamlSection::read(const std::string& key, std::int64_t& value, std::int64_t min,
                       std::int64_t max) {
  if (!has(key)) return;
  used_.insert(key);
  const YAML::Node n = node_[key];
  if (!n.IsScalar()) fail(key, "expected an integer, got " + describeNode(n));
  std::int64_t v = 0;
  try {
    v = n.as<std::int64_t>();
  } catch (const YAML::Exception&) {
    fail(key, "expected an integer, got " + describeNode(n));
  }
  if (v < min || v > max) fail(key, "value " + std::to_string(v) + " outside " + rangeText(min, max));
  value = v;
}

void YamlSection::read(const std::string& key, int& value, int min, int max) {
  std::int64_t v = value;
  read(key, v, min, max);
  value = static_cast<int>(v);
}

void YamlSection::read(const std::string& key, std::uint64_t& value) {
  if (!has(key)) return;
  used_.insert(key);
  const YAML::Node n = node_[key];
  const std::string what = "expected a non-negative integer, got " + describeNode(n);
  if (!n.IsScalar() || n.Scalar().empty() || n.Scalar()[0] == '-') fail(key, what);
  try {
    value = n.as<std::uint64_t>();
  } catch (const YAML::Exception&) {
    fail(key, what);
  }
}

void YamlSection::read(const std::string& key, bool& value) {
  if (!has(key)) return;
  used_.insert(key);
  const YAML::Node n = node_[key];
  if (!n.IsScalar()) fail(key, "expected true or false, got " + describeNode(n));
  try {
    value = n.as<bool>();
  } catch (const YAML::Exception&) {
    fail(key, "expected true or false, got " + describeNode(n));
  }
}

void YamlSection::read(const std::string& key, std::string& value,
                       const std::vector<std::string>& allowed) {
  if (!has(key)) return;
  used_.insert(key);
  const YAML::Node n = node_[key];
  if (!n.IsScalar()) fail(key, "expected a string, got " + describeNode(n));
  const std::string s = n.Scalar();
  if (!allowed.empty()) {
    bool ok = false;
    std::string list;
    for (const auto& a : allowed) {
      ok = ok || a == s;
      list += (list.empty() ? "" : ", ") + a;
    }
    if (!ok) fail(key, "'" + s + "' is not one of: " + list);
  }
  value = s;
}

bool YamlSection::readList(const std::string& key, std::vector<double>& values,
                           int expected_size) {
  if (!has(key)) return false;
  used_.insert(key);
  const YAML::Node n = node_[key];
  if (!n.IsSequence()) fail(key, "expected a list of numbers, got " + describeNode(n));
  if (expected_size >= 0 && static_cast<int>(n.size()) != expected_size) {
    fail(key, "expected " + std::to_string(expected_size) + " numbers (row-major), got " +
                  std::to_string(n.size()));
  }
  std::vector<double> out;
  out.reserve(n.size());
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string where = "element " + std::to_string(i) + " ";
    double v = 0.0;
    if (!n[i].IsScalar()) fail(key, where + "is not a number, got " + describeNode(n[i]));
    try {
      v = n[i].as<double>();
    } catch (const YAML::Exception&) {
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

YAML::Node YamlSection::raw(const std::string& key) {
  if (!has(key)) return YAML::Node(YAML::NodeType::Undefined);
  used_.insert(key);
  return node_[key];
}

void YamlSection::finish() const {
  if (!node_.IsDefined() || !node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string key = kv.first.Scalar();
    if (used_.count(key) == 0) {
      throw Error(source_ + lineSuffix(kv.first) + ": unknown key '" + fullKey(key) + "'");
    }
  }
}

}  // namespace fcvio::io
