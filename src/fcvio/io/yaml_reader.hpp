#pragma once
// Strict YAML reading for parameter structs: every key must be known, of the
// right type and inside its range; errors name the file, the line and the full
// key path ("config.yaml:12: key 'filter.ukf.alpha': ..."). The describe()
// reader (config_visitors.hpp) is built on this section reader.

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "fcvio/core/error.hpp"

namespace fcvio::io {

/// Parses YAML text; a syntax error throws fcvio::Error "source:line: ...".
YAML::Node parseYamlText(const std::string& text, const std::string& source);

class YamlSection {
 public:
  /// `path` is the dotted key of this section ("" for the root), `source` the
  /// file name. `node` must be a map, null or undefined (an empty section).
  /// Duplicate or non-scalar keys are rejected here.
  YamlSection(YAML::Node node, std::string path, std::string source);

  /// Reads an optional scalar; missing keys keep the struct's default.
  void read(const std::string& key, double& value, double min, double max);
  void read(const std::string& key, int& value, int min, int max);
  void read(const std::string& key, std::int64_t& value, std::int64_t min, std::int64_t max);
  void read(const std::string& key, std::uint64_t& value);
  void read(const std::string& key, bool& value);
  void read(const std::string& key, std::string& value, const std::vector<std::string>& allowed = {});
  /// Fixed-size matrix from a flat row-major list of rows*cols numbers.
  template <int Rows, int Cols, int Options, int MaxRows, int MaxCols>
  void read(const std::string& key, Eigen::Matrix<double, Rows, Cols, Options, MaxRows, MaxCols>& value) {
    static_assert(Rows > 0 && Cols > 0, "only fixed-size matrices");
    std::vector<double> flat;
    if (!readList(key, flat, Rows * Cols)) return;
    for (int r = 0; r < Rows; ++r)
      for (int c = 0; c < Cols; ++c) value(r, c) = flat[static_cast<std::size_t>(r * Cols + c)];
  }
  /// A list of finite numbers of any length (or exactly `expected_size` when >= 0).
  bool readList(const std::string& key, std::vector<double>& values, int expected_size = -1);

  bool has(const std::string& key) const;
  /// A nested section (an empty one if the key is absent). Must be a map.
  YamlSection section(const std::string& key);
  /// The sequence node of a key (marks it used); undefined when absent.
  /// Anything else than a list is an error.
  YAML::Node list(const std::string& key);

  /// Throws if the section holds keys that nothing read.
  void finish() const;

  const std::string& path() const { return path_; }
  const std::string& source() const { return source_; }
  std::string fullKey(const std::string& key) const;
  /// Throws "source:line: key 'path.key': what" (line of the key's value if present).
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;

 private:
  /// The value of `key` as T (marks it used); nullopt when absent. Not a
  /// scalar of that type: throws "expected <expected>, got ...".
  template <class T>
  std::optional<T> scalar(const std::string& key, const std::string& expected);

  YAML::Node node_;
  std::string path_;
  std::string source_;
  std::set<std::string> used_;
};

/// ":line" (1-based) of a node, or "" when yaml-cpp has no position for it.
std::string lineSuffix(const YAML::Node& node);

}  // namespace fcvio::io
