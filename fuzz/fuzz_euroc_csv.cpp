// libFuzzer target: the three EuRoC CSV files (camera data.csv, imu0/data.csv,
// state_groundtruth_estimate0/data.csv) on the same input.
#include "fcvio/datasets/euroc.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace fcvio;
  const std::string text = fuzz::asText(data, size);
  fuzz::expectResultOrNamedError([&] { (void)datasets::parseEurocCameraCsv(text, fuzz::kSource); });
  fuzz::expectResultOrNamedError([&] {
    for (const ImuSample& s : datasets::parseEurocImuCsv(text, fuzz::kSource)) {
      fuzz::expectFinite(s.accel_i.norm() + s.gyro_i.norm(), "IMU sample");
    }
  });
  fuzz::expectResultOrNamedError([&] {
    const auto gt = datasets::parseEurocGroundTruthCsv(text, fuzz::kSource);
    for (const auto& s : gt) fuzz::expectFinite(s.state.T_w_i.p.norm() + s.state.T_w_i.q.norm(), "ground-truth pose");
    if (gt.size() >= 2) {  // interpolation between the parsed samples must stay finite
      const TimestampNs mid = gt.front().t_ns + (gt.back().t_ns - gt.front().t_ns) / 2;
      const auto s = datasets::interpolateGroundTruth(gt, mid);
      fuzz::expectFinite(s.state.T_w_i.p.norm() + s.state.T_w_i.q.norm(), "interpolated pose");
    }
  });
  return 0;
}
