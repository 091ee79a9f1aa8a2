// Bad or empty input to the filter: clear errors, documented recovery, never NaN.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "fcvio/core/error.hpp"
#include "fcvio/filter/vio_filter.hpp"

using namespace fcvio;
using namespace fcvio::filter;

namespace {

Rig testRig() {
  geometry::Matrix34d P;
  P << 721.5377, 0, 609.5593, 0, 0, 721.5377, 172.854, 0, 0, 0, 1, 0;
  Rig rig;
  rig.camera = geometry::PinholeCamera::fromProjection(P, 1242, 375);
  Eigen::Matrix3d R_i_c;
  R_i_c << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // camera z forward = IMU x
  rig.T_i_c.q = Eigen::Quaterniond(R_i_c);
  rig.T_i_c.p = {1.0, -0.3, 0.7};
  return rig;
}

ImuSample levelAtRest(TimestampNs t) { return {t, {0, 0, 9.81}, {0, 0, 0}}; }

VioFilter initializedFilter(double speed = 10.0, const FilterParams& params = FilterParams{}) {
  VioFilter f(params, testRig());
  InitialState init;
  init.v_w = {speed, 0, 0};
  f.initialize(init, FrameObservations{0, {}}, levelAtRest(0));
  return f;
}

}  // namespace

TEST(FilterInputs, ProcessBeforeInitializeIsAnError) {
  VioFilter f(FilterParams{}, testRig());
  EXPECT_THROW(f.processFrame({100, {}}, {}), Error);
}

TEST(FilterInputs, UnknownMeasurementModelIsAnErrorWhenTheFilterIsBuilt) {
  FilterParams p;
  for (const char* name : {"transfer", "transfer_eiv", "nullspace"}) {
    p.measurement.model = name;
    EXPECT_STREQ(toString(VioFilter(p, testRig()).measurementModel()), name);
  }
  p.measurement.model = "null-space";
  try {
    VioFilter f(p, testRig());
    FAIL() << "no error for an unknown model";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("filter.measurement.model"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'null-space'"), std::string::npos) << e.what();
  }
}

TEST(FilterInputs, DegenerateVehicleAxesAreAnErrorWhenTheFilterIsBuilt) {
  FilterParams p;
  p.nhc.enabled = true;
  EXPECT_NO_THROW(VioFilter(p, testRig()));
  for (const Eigen::Vector3d& up : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(2, 0, 0.01)}) {
    p.nhc.up_i = up;
    try {
      VioFilter f(p, testRig());
      FAIL() << "no error for up_i " << up.transpose();
    } catch (const Error& e) { EXPECT_NE(std::string(e.what()).find("filter.nhc"), std::string::npos) << e.what(); }
  }
  p.nhc.enabled = false;  // off: the axes are not read
  EXPECT_NO_THROW(VioFilter(p, testRig()));
}

TEST(FilterInputs, FrameTimeGoingBackwardsIsAnError) {
  VioFilter f = initializedFilter();
  f.processFrame({100'000'000, {}}, {});
  try {
    f.processFrame({50'000'000, {}}, {});
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not after the previous frame"), std::string::npos) << e.what();
  }
}

TEST(FilterInputs, NonFiniteImuIsAnError) {
  VioFilter f = initializedFilter();
  ImuSample bad = levelAtRest(50'000'000);
  bad.accel_i.x() = std::nan("");
  const std::vector<ImuSample> imu{bad};
  EXPECT_THROW(f.processFrame({100'000'000, {}}, imu), Error);
  // The filter was not touched by the rejected frame.
  EXPECT_TRUE(f.state().allFinite());
}

TEST(FilterInputs, ImuOutOfOrderIsAnError) {
  VioFilter f = initializedFilter();
  const std::vector<ImuSample> imu{levelAtRest(60'000'000), levelAtRest(40'000'000)};
  EXPECT_THROW(f.processFrame({100'000'000, {}}, imu), Error);
  const std::vector<ImuSample> late{levelAtRest(150'000'000)};
  EXPECT_THROW(f.processFrame({100'000'000, {}}, late), Error);
}

TEST(FilterInputs, FramesWithoutFeaturesCoastOnTheImu) {
  // The non-holonomic rows (filter.nhc) are an update too, satisfied here: with
  // them the mean moves only by the unscented transform's second-order terms
  // of the changed covariance; without them not at all.
  for (const bool nhc : {false, true}) {
    FilterParams params;
    params.nhc.enabled = nhc;
    VioFilter g = initializedFilter(10.0, params);
    for (int k = 1; k <= 20; ++k) {
      const std::vector<ImuSample> imu{levelAtRest(k * 100'000'000LL)};
      const FrameReport r = g.processFrame({k * 100'000'000LL, {}}, imu);
      EXPECT_EQ(r.kind, UpdateKind::kCoasted);
      EXPECT_EQ(r.nhc_applied, nhc);
    }
    EXPECT_NEAR(g.state().p_w_i1.x(), 20.0, nhc ? 1e-4 : 1e-9) << "nhc " << nhc;
    EXPECT_NEAR(g.state().p_w_i1.y(), 0.0, nhc ? 1e-4 : 1e-9) << "nhc " << nhc;
  }
  VioFilter f = initializedFilter(10.0);
  for (int k = 1; k <= 20; ++k) {
    const std::vector<ImuSample> imu{levelAtRest(k * 100'000'000LL)};
    const FrameReport r = f.processFrame({k * 100'000'000LL, {}}, imu);
    EXPECT_EQ(r.kind, UpdateKind::kCoasted);
    EXPECT_FALSE(r.note.empty());
  }
  // Constant 10 m/s for 2 s as the IMU says; covariance grew but is finite.
  EXPECT_NEAR(f.state().p_w_i1.x(), 20.0, 1e-4);
  EXPECT_TRUE(f.covariance().allFinite());
  EXPECT_GT(f.covariance()(idx::kP1, idx::kP1),
            FilterParams{}.prior.position_sigma_m * FilterParams{}.prior.position_sigma_m);
}

TEST(FilterInputs, FeaturesWithNanPixelsAreIgnored) {
  VioFilter f = initializedFilter(10.0);
  FrameObservations frame{100'000'000, {{1, {std::nan(""), 3.0}}, {2, {100.0, 100.0}}}};
  const FrameReport r = f.processFrame(frame, {});
  EXPECT_TRUE(f.state().allFinite());
  EXPECT_EQ(r.features_in_frame, 2);
}
