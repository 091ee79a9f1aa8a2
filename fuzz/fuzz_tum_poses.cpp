// libFuzzer target: a TUM trajectory file (t x y z qx qy qz qw); accepted files must round-trip.
#include "fcvio/io/trajectory_io.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace fcvio;
  const std::string text = fuzz::asText(data, size);
  fuzz::expectResultOrNamedError([&] {
    const std::vector<StampedPose> poses = io::parseTumPoses(text, fuzz::kSource);
    for (const StampedPose& p : poses) fuzz::expectFinite(p.pose.p.norm() + p.pose.q.norm(), "TUM pose");
    fuzz::expectNoError("TUM round trip", [&] {
      if (io::parseTumPoses(io::formatTumPoses(poses), "written").size() != poses.size())
        fuzz::violation("TUM round trip changed the pose count");
    });
  });
  return 0;
}
