// libFuzzer target: a EuRoC sensor.yaml, read as a camera and as a plain sensor (T_BS only).
#include "fcvio/datasets/euroc.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace fcvio;
  const std::string text = fuzz::asText(data, size);
  fuzz::expectResultOrNamedError([&] {
    const datasets::EurocCameraCalib c = datasets::parseEurocCameraYaml(text, fuzz::kSource);
    fuzz::expectFinite(c.camera.K.norm() + c.T_B_S.p.norm(), "camera calibration");
  });
  fuzz::expectResultOrNamedError([&] {
    const Pose T = datasets::parseEurocSensorExtrinsics(text, fuzz::kSource);
    fuzz::expectFinite(T.p.norm() + T.q.norm(), "T_BS");
  });
  return 0;
}
