#pragma once
// Strict YAML reading for parameter structs: every key must be known, of the
// right type and inside its range; errors name the file and the full key path.
// The single place where config text becomes structs is io/config.cpp (and its
// per-module parts); this helper keeps those parsers short.

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <set>
#include <string>
#include <vector>

#include "fcvio/core/error.hpp"

namespace fcvio::io {

class YamlSection {
 public:
  /// `path` is the dotted key of this section ("" for the root), `source` the file name.
  YamlSection(YAML::Node node, std::string path, std::string source);

  /// Reads an optional scalar; missing keys keep the struct's default.
  void read(const std::string& key, double& value, double min, double max);
  void read(const std::string& key, int& value, int min, int max);
  void read(const std::string& key, std::uint64_t& value);
  void read(const std::string& key, bool& value);
  void read(const std::string& key, std::string& value, const std::vector<std::string>& allowed = {});
  /// Fixed-size matrix from a flat row-major list of rows*cols numbers.
  template <int Rows, int Cols>
  void read(const std::string& key, Eigen::Matrix<double, Rows, Cols>& value) {
    std::vector<double> flat;
    if (!readList(key, flat, Rows * Cols)) return;
    for (int r = 0; r < Rows; ++r)
      for (int c = 0; c < Cols; ++c) value(r, c) = flat[static_cast<std::size_t>(r * Cols + c)];
  }
  /// A list of numbers of any length (or exactly `expected_size` when >= 0).
  bool readList(const std::string& key, std::vector<double>& values, int expected_size = -1);

  bool has(const std::string& key) const;
  /// A nested section (an empty one if the key is absent). Must be a map.
  YamlSection section(const std::string& key);
  /// The raw node of a key (marks it used); for lists of maps.
  YAML::Node raw(const std::string& key);

  /// Throws if the section holds keys that nothing read.
  void finish() const;

  const std::string& path() const { return path_; }
  const std::string& source() const { return source_; }
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;

 private:
  std::string fullKey(const std::string& key) const;
  YAML::Node node_;
  std::string path_;
  std::string source_;
  std::set<std::string> used_;
};

}  // namespace fcvio::io
