// libFuzzer target: a KITTI trajectory file (12 numbers a line); accepted files must round-trip.
#include "fcvio/io/trajectory_io.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace fcvio;
  const std::string text = fuzz::asText(data, size);
  fuzz::expectResultOrNamedError([&] {
    const std::vector<Pose> poses = io::parseKittiPoses(text, fuzz::kSource);
    for (const Pose& p : poses) fuzz::expectFinite(p.p.norm() + p.q.norm(), "KITTI pose");
    fuzz::expectNoError("KITTI round trip", [&] {
      if (io::parseKittiPoses(io::formatKittiPoses(poses), "written").size() != poses.size())
        fuzz::violation("KITTI round trip changed the pose count");
    });
  });
  return 0;
}
