#include "fcvio/io/yaml_reader.hpp"

#include <cmath>
#include <sstream>

namespace fcvio::io {

namespace {
std::string lineOf(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  if (mark.line < 0) return "";
  return ":" + std::to_string(mark.line + 1);
}
}  // namespace

YamlSection::YamlSection(YAML::Node node, std::string path, std::string source)
    : node_(std::move(node)), path_(std::move(path)), source_(std::move(source)) {
  if (node_ && !node_.IsNull() && !node_.IsMap()) {
    throw Error(source_ + lineOf(node_) + ": key '" + (path_.empty() ? "<root>" : path_) +
                "' must be a map of keys");
  }
}

std::string YamlSection::fullKey(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

void YamlSection::fail(const std::string& key, const std::string& what) const {
  YAML::Node n = (node_ && node_.IsMap() && node_[key]) ? node_[key] : node_;
  throw Error(source_ + lineOf(n) + ": key '" + fullKey(key) + "': " + what);
}

bool YamlSection::has(const std::string& key) const {
  return node_ && node_.IsMap() && node_[key].IsDefined();
}

void YamlSection::read(const std::string& key, double& value, double min, double max) {
  if (!has(key)) return;
  used_.insert(key);
  const YAML::Node n = node_[key];
  double v = 0.0;
  if (!n.IsScalar()) fail(key, "expected a number");
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(key, "expected a number, got '" + n.Scalar() + "'");
  }
  if (!std::isfinite(v)) fail(key, "must be finite");
  if (v < min || v > max) {
    std::ostringstream os;
    os << "value " << v << " outside [" << min << ", " << max << "]";
    fail(key, os.str());
  }
  value = v;
}

void YamlSection::read(const std::string& key, int& value, int min, int max) {
  if (!has(key)) return;
  used_.insert(key);
  const YAML::Node n = node_[key];
  long long v = 0;
  if (!n.IsScalar()) fail(key, "expected an integer");
  try {
    v = n.as<long long>();
  } catch (const YAML::Exception&) {
    fail(key, "expected an integer, got '" + n.Scalar() + "'");
  }
  if (v < min || v > max) {
    fail(key, "value " + std::to_string(v) + " outside [" + std::to_string(min) + ", " +
                  std::to_string(max) + "]");
  }
  value = static_cast<int>(v);
}

void YamlSection::read(const std::string& key, std::uint64_t& value) {
  if (!has(key)) return;
  used_.insert(key);
  const YAML::Node n = node_[key];
  if (!n.IsScalar()) fail(key, "expected a non-negative integer");
  if (!n.Scalar().empty() && n.Scalar()[0] == '-') fail(key, "expected a non-negative integer");
  try {
    value = n.as<std::uint64_t>();
  } catch (const YAML::Exception&) {
    fail(key, "expected a non-negative integer, got '" + n.Scalar() + "'");
  }
}

void YamlSection::read(const std::string& key, bool& value) {
  if (!has(key)) return;
  used_.insert(key);
  const YAML::Node n = node_[key];
  if (!n.IsScalar()) fail(key, "expected true or false");
  try {
    value = n.as<bool>();
  } catch (const YAML::Exception&) {
    fail(key, "expected true or false, got '" + n.Scalar() + "'");
  }
}

void YamlSection::read(const std::string& key, std::string& value,
                       const std::vector<std::string>& allowed) {
  if (!has(key)) return;
  used_.insert(key);
  const YAML::Node n = node_[key];
  if (!n.IsScalar()) fail(key, "expected a string");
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
  if (!n.IsSequence()) fail(key, "expected a list of numbers");
  if (expected_size >= 0 && static_cast<int>(n.size()) != expected_size) {
    fail(key, "expected " + std::to_string(expected_size) + " numbers, got " +
                  std::to_string(n.size()));
  }
  std::vector<double> out;
  out.reserve(n.size());
  for (std::size_t i = 0; i < n.size(); ++i) {
    double v = 0.0;
    try {
      v = n[i].as<double>();
    } catch (const YAML::Exception&) {
      fail(key, "element " + std::to_string(i) + " is not a number");
    }
    if (!std::isfinite(v)) fail(key, "element " + std::to_string(i) + " must be finite");
    out.push_back(v);
  }
  values = std::move(out);
  return true;
}

YamlSection YamlSection::section(const std::string& key) {
  if (!has(key)) return YamlSection(YAML::Node(), fullKey(key), source_);
  used_.insert(key);
  const YAML::Node n = node_[key];
  if (!n.IsMap() && !n.IsNull()) fail(key, "expected a map of keys");
  return YamlSection(n, fullKey(key), source_);
}

YAML::Node YamlSection::raw(const std::string& key) {
  if (!has(key)) return YAML::Node();
  used_.insert(key);
  return node_[key];
}

void YamlSection::finish() const {
  if (!node_ || !node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string key = kv.first.as<std::string>();
    if (used_.count(key) == 0) {
      throw Error(source_ + lineOf(kv.first) + ": unknown key '" + fullKey(key) + "'");
    }
  }
}

}  // namespace fcvio::io
