#pragma once
// YAML for any struct with a describe() function. Each parameter struct lists
// its fields once:
//
//   template <class V> void describe(V& v, SimImuParams& p) {
//     v.field("rate_hz", p.rate_hz, 10.0, 1000.0, "IMU sample rate, Hz");  // double/int/int64: min, max, doc
//     v.field("seed", p.seed, "seed of the IMU-noise stream");              // uint64, bool, string, Eigen fixed-size:
//     doc v.choice("kind", p.kind, {"straight", "turn"}, "segment kind");       // string from a fixed set
//     v.section("imu", p.imu, "IMU synthesis");                              // nested struct with describe()
//     v.list("segments", p.segments, "trajectory segments, in order");       // std::vector<Struct with describe()>
//   }
//
// describe() is found by argument-dependent lookup, so it lives in the
// namespace of its struct. One visitor, FieldVisitor, walks it and hands every
// key to a backend:
//  - YamlFieldReader: strict YAML -> struct (unknown key, wrong type, out of
//    range or non-finite value: fcvio::Error "file:line: key 'a.b.c': ...";
//    missing keys keep the struct's values; matrices are flat row-major lists;
//    list elements start default-constructed).
//  - YamlFieldWriter: struct -> YAML with the doc (and range / choices) as a
//    comment above every key; doubles in shortest round-trip form.
// readYaml() and writeYaml() at the end are the entry points.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "fcvio/io/format.hpp"
#include "fcvio/io/yaml_reader.hpp"

namespace fcvio::io {

/// Walks describe(visitor, value); what happens to each key is the Backend's.
template <class Backend>
class FieldVisitor {
 public:
  explicit FieldVisitor(Backend backend) : backend_(std::move(backend)) {}

  /// A number (double, int, int64) and its allowed range.
  template <class T>
  void field(const std::string& key, T& value, std::type_identity_t<T> min, std::type_identity_t<T> max,
             const std::string& doc) {
    backend_.number(key, value, min, max, doc);
  }
  /// bool, uint64, string or a fixed-size Eigen matrix.
  template <class T>
  void field(const std::string& key, T& value, const std::string& doc) {
    backend_.leaf(key, value, doc);
  }
  void choice(const std::string& key, std::string& value, const std::vector<std::string>& allowed,
              const std::string& doc) {
    backend_.choice(key, value, allowed, doc);
  }

  template <class T>
  void section(const std::string& key, T& value, const std::string& doc) {
    FieldVisitor child(backend_.openSection(key));
    describe(child, value);
    backend_.closeSection(key, child.backend_, doc);
  }

  template <class T>
  void list(const std::string& key, std::vector<T>& values, const std::string& doc) {
    if (!backend_.openList(key, values)) return;
    for (std::size_t i = 0; i < values.size(); ++i) {
      FieldVisitor element(backend_.openElement(key, i));
      describe(element, values[i]);
      backend_.closeElement(element.backend_);
    }
    backend_.closeList(key, doc);
  }

  Backend& backend() { return backend_; }

 private:
  Backend backend_;
};

class YamlFieldReader {
 public:
  explicit YamlFieldReader(YamlSection section) : section_(std::move(section)) {}

  template <class T>
  void number(const std::string& key, T& value, T min, T max, const std::string& /*doc*/) {
    section_.read(key, value, min, max);
  }
  template <class T>
  void leaf(const std::string& key, T& value, const std::string& /*doc*/) {
    section_.read(key, value);
  }
  void choice(const std::string& key, std::string& value, const std::vector<std::string>& allowed,
              const std::string& /*doc*/) {
    section_.read(key, value, allowed);
  }

  YamlFieldReader openSection(const std::string& key) { return YamlFieldReader(section_.section(key)); }
  void closeSection(const std::string&, const YamlFieldReader& child, const std::string&) const { child.finish(); }

  /// A list present in the document replaces `values` by as many default
  /// elements; an absent one keeps them (false: nothing to read).
  template <class T>
  bool openList(const std::string& key, std::vector<T>& values) {
    list_ = section_.list(key);
    if (!list_.IsDefined()) return false;
    values.assign(list_.size(), T{});
    return true;
  }
  YamlFieldReader openElement(const std::string& key, std::size_t index) const;
  void closeElement(const YamlFieldReader& element) const { element.finish(); }
  void closeList(const std::string&, const std::string&) const {}

  /// Throws on keys of this section that no field read.
  void finish() const { section_.finish(); }

 private:
  YamlSection section_;
  YAML::Node list_;  ///< the list being read
};

class YamlFieldWriter {
 public:
  explicit YamlFieldWriter(int indent = 0) : indent_(indent) {}

  template <class T>
  void number(const std::string& key, T value, T min, T max, const std::string& doc) {
    if constexpr (std::is_floating_point_v<T>) {
      const std::string range = rangeText(min, max);
      line(key, formatDouble(value), doc, range.empty() ? "" : "range " + range);
    } else {
      const std::string range = rangeText(std::int64_t{min}, std::int64_t{max});
      line(key, std::to_string(value), doc, range.empty() ? "integer" : "integer " + range);
    }
  }
  void leaf(const std::string& key, bool value, const std::string& doc);
  void leaf(const std::string& key, std::uint64_t value, const std::string& doc);
  void leaf(const std::string& key, const std::string& value, const std::string& doc);
  template <int R, int C, int O, int MR, int MC>
  void leaf(const std::string& key, const Eigen::Matrix<double, R, C, O, MR, MC>& value, const std::string& doc) {
    std::vector<double> flat;
    for (int r = 0; r < R; ++r)
      for (int c = 0; c < C; ++c) flat.push_back(value(r, c));
    matrix(key, flat, R, C, doc);
  }
  void choice(const std::string& key, const std::string& value, const std::vector<std::string>& allowed,
              const std::string& doc);

  YamlFieldWriter openSection(const std::string& /*key*/) const { return YamlFieldWriter(indent_ + 2); }
  void closeSection(const std::string& key, const YamlFieldWriter& child, const std::string& doc);

  template <class T>
  bool openList(const std::string& /*key*/, const std::vector<T>& /*values*/) {
    items_.clear();
    return true;
  }
  YamlFieldWriter openElement(const std::string& /*key*/, std::size_t /*index*/) const {
    return YamlFieldWriter(indent_ + 4);
  }
  void closeElement(const YamlFieldWriter& element) { items_.push_back(element.str()); }
  void closeList(const std::string& key, const std::string& doc);

  /// Free comment lines ("# text") at the current indentation, word-wrapped.
  void comment(const std::string& text);
  const std::string& str() const { return out_; }

 private:
  void line(const std::string& key, const std::string& value, const std::string& doc, const std::string& extra);
  void matrix(const std::string& key, const std::vector<double>& flat, int rows, int cols, const std::string& doc);
  std::string pad() const { return std::string(static_cast<std::size_t>(indent_), ' '); }

  int indent_;
  std::string out_;
  std::vector<std::string> items_;  ///< the list being written, one text per element
};

/// Reads `value` strictly from a YAML document (missing keys keep its current values).
template <class T>
void readYaml(YamlSection document, T& value) {
  FieldVisitor<YamlFieldReader> reader{YamlFieldReader(std::move(document))};
  describe(reader, value);
  reader.backend().finish();
}

/// Documented YAML of `value`, below `header` as comment lines (none when empty).
template <class T>
std::string writeYaml(const T& value, const std::string& header = "") {
  T copy = value;  // describe() takes a mutable reference; the writer never changes it
  FieldVisitor<YamlFieldWriter> writer{YamlFieldWriter()};
  if (!header.empty()) writer.backend().comment(header);
  describe(writer, copy);
  return writer.backend().str();
}

}  // namespace fcvio::io
