#pragma once
// Field-description visitors. Each parameter struct lists its fields once:
//
//   template <class V> void describe(V& v, SimImuParams& p) {
//     v.field("rate_hz", p.rate_hz, 10.0, 1000.0, "IMU sample rate, Hz");  // double/int/int64: min, max, doc
//     v.field("seed", p.seed, "seed of the IMU-noise stream");              // uint64, bool, string, Eigen fixed-size: doc
//     v.choice("kind", p.kind, {"straight", "turn"}, "segment kind");       // string from a fixed set
//     v.section("imu", p.imu, "IMU synthesis");                              // nested struct with describe()
//     v.list("segments", p.segments, "trajectory segments, in order");       // std::vector<Struct with describe()>
//   }
//
// describe() is found by argument-dependent lookup, so it lives in the
// namespace of its struct. Three visitors walk it:
//  - Reader: strict YAML -> struct (unknown key, wrong type, out of range or
//    non-finite value: fcvio::Error "file:line: key 'a.b.c': ..."; missing keys
//    keep the struct's values; matrices are flat row-major lists; list elements
//    start default-constructed).
//  - Writer: struct -> YAML with the doc (and range / choices) as a comment
//    above every key; doubles in shortest round-trip form.
//  - Flattener: struct -> ("a.b.c", value text) pairs, for comparisons.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "fcvio/io/format.hpp"
#include "fcvio/io/yaml_reader.hpp"

namespace fcvio::io {

class Reader {
 public:
  explicit Reader(YamlSection section) : s_(std::move(section)) {}

  void field(const std::string& key, double& value, double min, double max, const std::string& doc);
  void field(const std::string& key, int& value, int min, int max, const std::string& doc);
  void field(const std::string& key, std::int64_t& value, std::int64_t min, std::int64_t max,
             const std::string& doc);
  void field(const std::string& key, std::uint64_t& value, const std::string& doc);
  void field(const std::string& key, bool& value, const std::string& doc);
  void field(const std::string& key, std::string& value, const std::string& doc);
  template <int R, int C, int O, int MR, int MC>
  void field(const std::string& key, Eigen::Matrix<double, R, C, O, MR, MC>& value,
             const std::string& /*doc*/) {
    s_.read(key, value);
  }
  void choice(const std::string& key, std::string& value, const std::vector<std::string>& allowed,
              const std::string& doc);

  template <class T>
  void section(const std::string& key, T& value, const std::string& /*doc*/) {
    Reader child(s_.section(key));
    describe(child, value);
    child.finish();
  }

  template <class T>
  void list(const std::string& key, std::vector<T>& values, const std::string& /*doc*/) {
    const YAML::Node n = s_.raw(key);
    if (!n.IsDefined()) return;
    if (!n.IsSequence()) s_.fail(key, "expected a list (- item per element)");
    std::vector<T> out;
    out.reserve(n.size());
    for (std::size_t i = 0; i < n.size(); ++i) {
      T element{};
      Reader child(YamlSection(n[i], s_.fullKey(key) + "[" + std::to_string(i) + "]", s_.source()));
      describe(child, element);
      child.finish();
      out.push_back(std::move(element));
    }
    values = std::move(out);
  }

  /// Throws on keys of this section that no field read.
  void finish() const { s_.finish(); }

 private:
  YamlSection s_;
};

class Writer {
 public:
  explicit Writer(int indent = 0) : indent_(indent) {}

  void field(const std::string& key, double& value, double min, double max, const std::string& doc);
  void field(const std::string& key, int& value, int min, int max, const std::string& doc);
  void field(const std::string& key, std::int64_t& value, std::int64_t min, std::int64_t max,
             const std::string& doc);
  void field(const std::string& key, std::uint64_t& value, const std::string& doc);
  void field(const std::string& key, bool& value, const std::string& doc);
  void field(const std::string& key, std::string& value, const std::string& doc);
  template <int R, int C, int O, int MR, int MC>
  void field(const std::string& key, Eigen::Matrix<double, R, C, O, MR, MC>& value,
             const std::string& doc) {
    std::vector<double> flat;
    for (int r = 0; r < R; ++r)
      for (int c = 0; c < C; ++c) flat.push_back(value(r, c));
    matrix(key, flat, R, C, doc);
  }
  void choice(const std::string& key, std::string& value, const std::vector<std::string>& allowed,
              const std::string& doc);

  template <class T>
  void section(const std::string& key, T& value, const std::string& doc) {
    Writer child(indent_ + 2);
    describe(child, value);
    sectionText(key, child.str(), doc);
  }

  template <class T>
  void list(const std::string& key, std::vector<T>& values, const std::string& doc) {
    std::vector<std::string> items;
    for (T& element : values) {
      Writer child(indent_ + 4);
      describe(child, element);
      items.push_back(child.str());
    }
    listText(key, items, doc);
  }

  /// Free comment lines ("# text") at the current indentation.
  void comment(const std::string& text);
  void blankLine() { out_ += "\n"; }
  const std::string& str() const { return out_; }

 private:
  void line(const std::string& key, const std::string& value, const std::string& doc,
            const std::string& extra);
  void matrix(const std::string& key, const std::vector<double>& flat, int rows, int cols,
              const std::string& doc);
  void sectionText(const std::string& key, const std::string& body, const std::string& doc);
  void listText(const std::string& key, const std::vector<std::string>& items, const std::string& doc);
  std::string pad() const { return std::string(static_cast<std::size_t>(indent_), ' '); }

  int indent_;
  std::string out_;
};

/// Collects ("a.b[0].c", value text) for every leaf; values print exactly as
/// the Writer prints them, so equal lists mean equal structs.
class Flattener {
 public:
  using Entries = std::vector<std::pair<std::string, std::string>>;
  explicit Flattener(std::string prefix = "") : prefix_(std::move(prefix)) {}

  void field(const std::string& key, double& value, double, double, const std::string&);
  void field(const std::string& key, int& value, int, int, const std::string&);
  void field(const std::string& key, std::int64_t& value, std::int64_t, std::int64_t,
             const std::string&);
  void field(const std::string& key, std::uint64_t& value, const std::string&);
  void field(const std::string& key, bool& value, const std::string&);
  void field(const std::string& key, std::string& value, const std::string&);
  template <int R, int C, int O, int MR, int MC>
  void field(const std::string& key, Eigen::Matrix<double, R, C, O, MR, MC>& value,
             const std::string&) {
    for (int r = 0; r < R; ++r)
      for (int c = 0; c < C; ++c)
        add(key + "(" + std::to_string(r) + "," + std::to_string(c) + ")", formatDouble(value(r, c)));
  }
  void choice(const std::string& key, std::string& value, const std::vector<std::string>&,
              const std::string&);

  template <class T>
  void section(const std::string& key, T& value, const std::string&) {
    Flattener child(join(key));
    describe(child, value);
    append(child);
  }
  template <class T>
  void list(const std::string& key, std::vector<T>& values, const std::string&) {
    add(key + ".size", std::to_string(values.size()));
    for (std::size_t i = 0; i < values.size(); ++i) {
      Flattener child(join(key) + "[" + std::to_string(i) + "]");
      describe(child, values[i]);
      append(child);
    }
  }

  const Entries& entries() const { return entries_; }

 private:
  std::string join(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }
  void add(const std::string& key, std::string value) { entries_.emplace_back(join(key), std::move(value)); }
  void append(const Flattener& child) {
    entries_.insert(entries_.end(), child.entries_.begin(), child.entries_.end());
  }
  std::string prefix_;
  Entries entries_;
};

// ---- Generic helpers for any struct with a describe() --------------------------

/// Reads `value` from YAML text strictly (missing keys keep its current values).
template <class T>
void readYaml(const std::string& yaml_text, const std::string& source_name, T& value) {
  Reader reader(YamlSection(parseYamlText(yaml_text, source_name), "", source_name));
  describe(reader, value);
  reader.finish();
}

/// Documented YAML of `value`.
template <class T>
std::string writeYaml(const T& value) {
  T copy = value;  // describe() takes a mutable reference; the writer never changes it
  Writer writer;
  describe(writer, copy);
  return writer.str();
}

template <class T>
Flattener::Entries flatten(const T& value) {
  T copy = value;
  Flattener f;
  describe(f, copy);
  return f.entries();
}

/// "key: a != b" for every differing leaf (and for keys present on one side only).
std::vector<std::string> diffEntries(const Flattener::Entries& a, const Flattener::Entries& b);

template <class T>
std::vector<std::string> diffStructs(const T& a, const T& b) {
  return diffEntries(flatten(a), flatten(b));
}

}  // namespace fcvio::io
