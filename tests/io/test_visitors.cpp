// readYaml / writeYaml on a small struct that uses every kind of field.
#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

#include "fcvio/core/error.hpp"
#include "fcvio/io/config_visitors.hpp"

namespace demo {

struct Item {
  std::string kind = "a";
  double weight = 1.0;
  Eigen::Vector2d offset = Eigen::Vector2d(1.0, 2.0);
};
template <class V>
void describe(V& v, Item& p) {
  v.choice("kind", p.kind, {"a", "b"}, "item kind");
  v.field("weight", p.weight, 0.0, 10.0, "item weight, kg");
  v.field("offset", p.offset, "offset, m");
}

struct Inner {
  int count = 3;
  bool flag = true;
  Eigen::Matrix<double, 2, 3> M = (Eigen::Matrix<double, 2, 3>() << 1, 2, 3, 4, 5, 6).finished();
};
template <class V>
void describe(V& v, Inner& p) {
  v.field("count", p.count, 1, 10, "a count");
  v.field("flag", p.flag, "a flag");
  v.field("M", p.M, "a 2x3 matrix");
}

struct Outer {
  double x = 0.5;
  double unbounded = 0.0;
  std::int64_t t_ns = 5;
  std::uint64_t seed = 7;
  std::string name = "plain_name";
  Inner inner;
  std::vector<Item> items = {Item{}, Item{"b", 2.0, Eigen::Vector2d(3, 4)}};
};
template <class V>
void describe(V& v, Outer& p) {
  v.field("x", p.x, 0.0, 1.0, "a fraction\nsecond doc line");
  v.field("unbounded", p.unbounded, -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
          "no range");
  v.field("t_ns", p.t_ns, std::int64_t{0}, std::int64_t{1000000000000}, "a time, ns");
  v.field("seed", p.seed, "a seed");
  v.field("name", p.name, "a free string");
  v.section("inner", p.inner, "nested section");
  v.list("items", p.items, "a list of items");
}

}  // namespace demo

namespace {

using fcvio::io::writeYaml;

demo::Outer parse(const std::string& text) {
  demo::Outer o;
  fcvio::io::readYaml(fcvio::io::YamlSection(fcvio::io::parseYamlText(text, "test.yaml"), "", "test.yaml"), o);
  return o;
}

std::string errorOf(const std::string& text) {
  try {
    parse(text);
  } catch (const fcvio::Error& e) { return e.what(); }
  return "<no error>";
}

TEST(Visitors, EmptyDocumentKeepsDefaults) {
  EXPECT_EQ(writeYaml(parse("")), writeYaml(demo::Outer{}));
  EXPECT_EQ(writeYaml(parse("inner:\n")), writeYaml(demo::Outer{}));
}

TEST(Visitors, ReadsEveryKind) {
  const demo::Outer o = parse(
      "x: 0.25\nunbounded: -1e300\nt_ns: 999999999999\nseed: 18446744073709551615\n"
      "name: \"with space: and # hash\"\n"
      "inner: {count: 10, flag: false, M: [6, 5, 4, 3, 2, 1]}\n"
      "items:\n  - kind: b\n  - {weight: 3, offset: [-1, -2]}\n  - {}\n");
  EXPECT_EQ(o.x, 0.25);
  EXPECT_EQ(o.unbounded, -1e300);
  EXPECT_EQ(o.t_ns, 999999999999);
  EXPECT_EQ(o.seed, 18446744073709551615ULL);
  EXPECT_EQ(o.name, "with space: and # hash");
  EXPECT_EQ(o.inner.count, 10);
  EXPECT_FALSE(o.inner.flag);
  EXPECT_EQ(o.inner.M(0, 0), 6.0);
  EXPECT_EQ(o.inner.M(0, 2), 4.0);  // row-major
  EXPECT_EQ(o.inner.M(1, 0), 3.0);
  ASSERT_EQ(o.items.size(), 3u);
  // Each element starts default-constructed, not from the previous list.
  EXPECT_EQ(o.items[0].kind, "b");
  EXPECT_EQ(o.items[0].weight, 1.0);
  EXPECT_EQ(o.items[1].kind, "a");
  EXPECT_EQ(o.items[1].weight, 3.0);
  EXPECT_EQ(o.items[1].offset, Eigen::Vector2d(-1, -2));
  EXPECT_EQ(writeYaml(o.items[2]), writeYaml(demo::Item{}));
}

TEST(Visitors, EmptyListReplacesDefault) { EXPECT_TRUE(parse("items: []").items.empty()); }

TEST(Visitors, WriterRoundTripsExactly) {
  demo::Outer o;
  o.x = 0.1;  // not exactly representable: must still round-trip bit-exactly
  o.unbounded = -1.0 / 3.0;
  o.t_ns = 123456789012;
  o.seed = 18446744073709551615ULL;
  o.name = "needs \"quotes\"\\ and: colons\n";
  o.inner.M(1, 2) = 6.02214076e23;
  o.inner.flag = false;
  o.items[1].offset = Eigen::Vector2d(1e-300, -0.0);
  o.items.push_back(demo::Item{"b", 9.5, Eigen::Vector2d(5, 6)});
  const std::string text = writeYaml(o);
  const demo::Outer back = parse(text);
  EXPECT_EQ(back.x, o.x);
  EXPECT_EQ(back.unbounded, o.unbounded);
  EXPECT_EQ(back.inner.M(1, 2), o.inner.M(1, 2));
  EXPECT_EQ(back.name, o.name);
  EXPECT_EQ(writeYaml(back), text);
}

TEST(Visitors, WriterDocumentsEveryKey) {
  demo::Outer o;
  o.items.clear();
  const std::string text = writeYaml(o);
  for (const char* expected :
       {"# a fraction\n# second doc line; range [0, 1]\nx: 0.5\n", "# no range\nunbounded: 0\n",
        "# a time, ns; integer [0, 1000000000000]\nt_ns: 5\n", "# a seed; integer >= 0\nseed: 7\n",
        "name: plain_name\n", "# nested section\ninner:\n  # a count; integer [1, 10]\n  count: 3\n",
        "  # a flag; true or false\n  flag: true\n", "  M: [1, 2, 3,\n      4, 5, 6]\n", "items: []\n"}) {
    EXPECT_NE(text.find(expected), std::string::npos) << "missing:\n" << expected << "\nin:\n" << text;
  }
}

TEST(Visitors, WriterListElementsStartWithDash) {
  const std::string text = writeYaml(demo::Outer{});
  EXPECT_NE(text.find("items:\n  - # item kind; one of: a, b\n    kind: a\n"), std::string::npos) << text;
  EXPECT_NE(text.find("  - # item kind; one of: a, b\n    kind: b\n"), std::string::npos) << text;
}

TEST(Visitors, UnknownKeysNameTheFullPathAndLine) {
  EXPECT_EQ(errorOf("x: 0.5\ny: 1\n"), "test.yaml:2: unknown key 'y'");
  EXPECT_EQ(errorOf("inner:\n  count: 2\n  cuont: 3\n"), "test.yaml:3: unknown key 'inner.cuont'");
  EXPECT_EQ(errorOf("items:\n  - kind: a\n  - kind: b\n    wieght: 2\n"), "test.yaml:4: unknown key 'items[1].wieght'");
}

TEST(Visitors, WrongTypesNameTheKey) {
  EXPECT_EQ(errorOf("x: abc"), "test.yaml:1: key 'x': expected a number, got 'abc'");
  EXPECT_EQ(errorOf("x: [1]"), "test.yaml:1: key 'x': expected a number, got a list");
  EXPECT_EQ(errorOf("x:"), "test.yaml:1: key 'x': expected a number, got nothing");
  EXPECT_EQ(errorOf("inner: {count: 2.5}"), "test.yaml:1: key 'inner.count': expected an integer, got '2.5'");
  EXPECT_EQ(errorOf("seed: -1"), "test.yaml:1: key 'seed': expected a non-negative integer, got '-1'");
  EXPECT_EQ(errorOf("inner: {flag: maybe}"), "test.yaml:1: key 'inner.flag': expected true or false, got 'maybe'");
  EXPECT_EQ(errorOf("name: [a]"), "test.yaml:1: key 'name': expected a string, got a list");
  EXPECT_EQ(errorOf("inner: 3"), "test.yaml:1: key 'inner': expected a map of keys, got '3'");
  EXPECT_EQ(errorOf("items: {kind: a}"), "test.yaml:1: key 'items': expected a list (- item per element)");
  EXPECT_EQ(errorOf("items: [3]"), "test.yaml:1: key 'items[0]' must be a map of keys, got '3'");
  EXPECT_EQ(errorOf("items: [{kind: c}]"), "test.yaml:1: key 'items[0].kind': 'c' is not one of: a, b");
  EXPECT_EQ(errorOf("- 1"), "test.yaml:1: key '<root>' must be a map of keys, got a list");
}

TEST(Visitors, RangesAndNonFiniteValuesAreRejected) {
  EXPECT_EQ(errorOf("x: 1.5"), "test.yaml:1: key 'x': value 1.5 outside [0, 1]");
  EXPECT_EQ(errorOf("x: -0.1"), "test.yaml:1: key 'x': value -0.1 outside [0, 1]");
  EXPECT_EQ(errorOf("x: .nan"), "test.yaml:1: key 'x': must be finite, got '.nan'");
  EXPECT_EQ(errorOf("unbounded: .inf"), "test.yaml:1: key 'unbounded': must be finite, got '.inf'");
  EXPECT_EQ(errorOf("inner: {count: 0}"), "test.yaml:1: key 'inner.count': value 0 outside [1, 10]");
  EXPECT_EQ(errorOf("t_ns: 1000000000001"), "test.yaml:1: key 't_ns': value 1000000000001 outside [0, 1000000000000]");
  EXPECT_EQ(errorOf("items: [{weight: 11}]"), "test.yaml:1: key 'items[0].weight': value 11 outside [0, 10]");
}

TEST(Visitors, MatricesNeedTheExactCount) {
  EXPECT_EQ(errorOf("inner:\n  M: [1, 2, 3, 4, 5]\n"),
            "test.yaml:2: key 'inner.M': expected 6 numbers (row-major), got 5");
  EXPECT_EQ(errorOf("inner: {M: [[1, 2, 3], [4, 5, 6]]}"),
            "test.yaml:1: key 'inner.M': expected 6 numbers (row-major), got 2");
  EXPECT_EQ(errorOf("inner: {M: [1, 2, 3, 4, 5, .inf]}"), "test.yaml:1: key 'inner.M': element 5 must be finite");
  EXPECT_EQ(errorOf("inner: {M: [1, 2, 3, 4, 5, x]}"),
            "test.yaml:1: key 'inner.M': element 5 is not a number, got 'x'");
  EXPECT_EQ(errorOf("items: [{offset: 1}]"), "test.yaml:1: key 'items[0].offset': expected a list of numbers, got '1'");
}

TEST(Visitors, DuplicateKeysAndSyntaxErrorsAreRejected) {
  EXPECT_EQ(errorOf("x: 0.1\nx: 0.2\n"), "test.yaml:2: duplicate key 'x'");
  const std::string e = errorOf("inner:\n  count: [1, 2\n");
  EXPECT_EQ(e.rfind("test.yaml:", 0), 0u) << e;
  EXPECT_NE(e.find("YAML syntax error"), std::string::npos) << e;
}

TEST(Visitors, StringsThatReadAsOtherTypesAreQuoted) {
  for (const char* name : {"true", "No", "1e3", "-4", ".inf", "null", "", "a: b", "# x", "- x", "tab\tand\\"}) {
    demo::Outer o;
    o.name = name;
    const std::string text = writeYaml(o);
    EXPECT_EQ(parse(text).name, name) << text;
  }
  demo::Outer o;
  o.name = "true";
  EXPECT_NE(writeYaml(o).find("name: \"true\"\n"), std::string::npos);
  o.name = "with space";
  EXPECT_NE(writeYaml(o).find("name: with space\n"), std::string::npos);
}

}  // namespace
