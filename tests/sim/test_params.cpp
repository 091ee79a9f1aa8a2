// SimParams field descriptions: every key snake_case and unique in its section,
// every default inside its declared range and choices, demo == defaults.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cctype>
#include <cstdint>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "fcvio/sim/sim_params.hpp"

namespace fcvio::sim {
namespace {

/// A visitor with the overload set of the config reader/writer; records
/// "path=value" lines and range violations.
class CheckVisitor {
 public:
  explicit CheckVisitor(std::string prefix = "") : prefix_(std::move(prefix)) {}

  void field(const std::string& key, double& v, double lo, double hi, const std::string& doc) {
    check(key, doc);
    if (!(v >= lo && v <= hi)) errors.push_back(path(key) + " out of range");
    add(key, v);
  }
  void field(const std::string& key, int& v, int lo, int hi, const std::string& doc) {
    check(key, doc);
    if (v < lo || v > hi) errors.push_back(path(key) + " out of range");
    add(key, v);
  }
  void field(const std::string& key, std::int64_t& v, std::int64_t lo, std::int64_t hi, const std::string& doc) {
    check(key, doc);
    if (v < lo || v > hi) errors.push_back(path(key) + " out of range");
    add(key, v);
  }
  void field(const std::string& key, std::uint64_t& v, const std::string& doc) { check(key, doc), add(key, v); }
  void field(const std::string& key, bool& v, const std::string& doc) { check(key, doc), add(key, v); }
  void field(const std::string& key, std::string& v, const std::string& doc) { check(key, doc), add(key, v); }
  template <int R, int C, int O, int MR, int MC>
  void field(const std::string& key, Eigen::Matrix<double, R, C, O, MR, MC>& v, const std::string& doc) {
    check(key, doc);
    std::ostringstream s;
    s.precision(15);
    s << v.transpose();
    lines.push_back(path(key) + "=" + s.str());
  }
  void choice(const std::string& key, std::string& v, const std::vector<std::string>& allowed, const std::string& doc) {
    check(key, doc);
    if (std::find(allowed.begin(), allowed.end(), v) == allowed.end()) errors.push_back(path(key) + " not a choice");
    add(key, v);
  }
  template <class T>
  void section(const std::string& key, T& value, const std::string& doc) {
    check(key, doc);
    CheckVisitor child(path(key));
    describe(child, value);
    merge(child);
  }
  template <class T>
  void list(const std::string& key, std::vector<T>& values, const std::string& doc) {
    check(key, doc);
    add(key + ".size", values.size());
    for (std::size_t i = 0; i < values.size(); ++i) {
      CheckVisitor child(path(key) + "[" + std::to_string(i) + "]");
      describe(child, values[i]);
      merge(child);
    }
  }

  std::vector<std::string> lines, errors;

 private:
  std::string path(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }
  void check(const std::string& key, const std::string& doc) {
    if (!keys_.insert(key).second) errors.push_back(path(key) + " duplicated");
    if (doc.empty()) errors.push_back(path(key) + " has no doc");
    if (key.empty() || !std::islower(static_cast<unsigned char>(key.front())))
      errors.push_back(path(key) + " not snake_case");
    for (const char c : key)
      if (!(std::islower(static_cast<unsigned char>(c)) || std::isdigit(static_cast<unsigned char>(c)) || c == '_'))
        errors.push_back(path(key) + " not snake_case");
  }
  template <class T>
  void add(const std::string& key, const T& v) {
    std::ostringstream s;
    s.precision(15);
    s << v;
    lines.push_back(path(key) + "=" + s.str());
  }
  void merge(const CheckVisitor& c) {
    lines.insert(lines.end(), c.lines.begin(), c.lines.end());
    errors.insert(errors.end(), c.errors.begin(), c.errors.end());
  }
  std::string prefix_;
  std::set<std::string> keys_;
};

std::vector<std::string> flatten(SimParams p) {
  CheckVisitor v;
  describe(v, p);
  EXPECT_TRUE(v.errors.empty()) << v.errors.front();
  return v.lines;
}

TEST(SimParams, DescriptionsAreCompleteAndDefaultsInRange) {
  const std::vector<std::string> lines = flatten(SimParams{});
  EXPECT_GT(lines.size(), 90u);
  // A few fields the brief names, with their defaults.
  const std::set<std::string> have(lines.begin(), lines.end());
  for (const char* expected :
       {"imu.rate_hz=100", "imu.accel_noise_sigma_mps2=0.25", "imu.gyro_noise_sigma_dps=0.26", "imu.bias_walk=0",
        "camera.rate_hz=10", "camera.max_depth_m=80", "camera.pixel_noise_sigma_px=1", "outliers.fraction=0.1",
        "bucketing.max_features=100", "bucketing.rows=4", "bucketing.cols=8", "traffic.enabled=1", "t0_ns=0",
        "trajectory.segments.size=9", "trajectory.segments[1].kind=turn", "scene.facade_offset_min_m=4",
        "scene.facade_offset_max_m=20", "scene.facade_height_max_m=12"})
    EXPECT_TRUE(have.count(expected)) << expected;
}

TEST(SimParams, DemoEqualsDefaultsAndNoiseFreeSwitchesEverythingOff) {
  EXPECT_EQ(flatten(demoSimParams()), flatten(SimParams{}));
  SimParams p;
  p.noise_free = true;
  p.imu.gyro_bias_radps = Eigen::Vector3d(0.01, 0.0, 0.0);
  const SimParams e = effectiveParams(p);
  EXPECT_FALSE(e.imu.noise);
  EXPECT_FALSE(e.imu.bias_walk);
  EXPECT_TRUE(e.imu.gyro_bias_radps.isZero());
  EXPECT_FALSE(e.camera.pixel_noise);
  EXPECT_FALSE(e.outliers.enabled);
  EXPECT_FALSE(e.traffic.enabled);
  EXPECT_EQ(e.imu.rate_hz, 100.0);
  EXPECT_EQ(flatten(effectiveParams(SimParams{})), flatten(SimParams{}));  // off by default: unchanged
}

}  // namespace
}  // namespace fcvio::sim
