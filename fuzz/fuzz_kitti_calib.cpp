// libFuzzer target: a KITTI calibration file ("key: n1 n2 ..." lines), then
// every key and count the reader asks for.
#include "fcvio/datasets/kitti_oxts.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace fcvio;
  const std::string text = fuzz::asText(data, size);
  fuzz::expectResultOrNamedError([&] {
    const datasets::KittiCalibFile calib = datasets::KittiCalibFile::parse(text, fuzz::kSource);
    const std::pair<const char*, std::size_t> wanted[] = {{"R", 9},          {"T", 3},         {"R_rect_00", 9},
                                                          {"P_rect_00", 12}, {"S_rect_00", 2}, {"P_rect_02", 12}};
    for (const auto& entry : wanted) {
      const char* key = entry.first;
      const std::size_t count = entry.second;
      fuzz::expectResultOrNamedError([&] {
        for (const double v : calib.get(key, count)) fuzz::expectFinite(v, key);
      });
    }
  });
  return 0;
}
