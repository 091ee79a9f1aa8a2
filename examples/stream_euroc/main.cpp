// stream_euroc DIR [CONFIG]: feeds an EuRoC ASL sequence (DIR holds mav0/)
// through fcvio::odometry::Odometry in time order, IMU sample by IMU sample
// and image by image, as a live system would, and prints one TUM line
// (t x y z qx qy qz qw, camera in the world) per estimated frame. The
// summary goes to stderr. Exit 1 with the reason on any error.
#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <exception>
#include <stdexcept>
#include <string>

#include "fcvio/config/config.hpp"
#include "fcvio/core/allocator.hpp"
#include "fcvio/datasets/euroc.hpp"
#include "fcvio/odometry/odometry.hpp"

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    std::fprintf(stderr, "usage: %s EUROC_DIR [CONFIG.yaml]\n", argv[0]);
    return 2;
  }
  // The front-end's per-frame image buffers stay in the heap instead of
  // being mapped and faulted in again each frame: 2-4x faster (allocator.hpp).
  fcvio::keepLargeBuffersInTheHeap();
  try {
    fcvio::datasets::EurocOptions options;
    options.path = argv[1];
    const fcvio::datasets::Recording rec = fcvio::datasets::loadEuroc(options);
    fcvio::config::Config config = argc == 3 ? fcvio::config::loadConfig(argv[2]) : fcvio::config::defaultConfig();
    config.frontend.type = "klt";
    if (!rec.on_road) config.filter.road.enabled = false;  // a drone: no road under the camera

    fcvio::filter::Rig rig;
    rig.camera = rec.camera;
    rig.T_i_c = rec.T_i_c;
    const fcvio::frontend::RadTan distortion{rec.distortion.k1, rec.distortion.k2, rec.distortion.p1,
                                             rec.distortion.p2};
    fcvio::odometry::Odometry odometry(config, rig, distortion);
    int estimated = 0, given = 0;
    odometry.setCallback([&](const fcvio::odometry::Result& r) {
      if (!r.estimated) return;
      ++estimated;
      const auto& p = r.T_w_c.p;
      const auto& q = r.T_w_c.q;
      std::printf("%.9f %.6f %.6f %.6f %.9f %.9f %.9f %.9f\n", 1e-9 * static_cast<double>(r.t_ns), p.x(), p.y(), p.z(),
                  q.x(), q.y(), q.z(), q.w());
    });
    // Merge the two streams by time, IMU first on a tie.
    std::size_t i = 0, k = 0;
    while (i < rec.imu.size() || k < rec.frame_times.size()) {
      if (k == rec.frame_times.size() || (i < rec.imu.size() && rec.imu[i].t_ns <= rec.frame_times[k])) {
        odometry.addImu(rec.imu[i++]);
        continue;
      }
      const cv::Mat image = cv::imread(rec.image_paths[k], cv::IMREAD_GRAYSCALE);
      if (image.empty()) throw std::runtime_error(rec.image_paths[k] + ": cannot read the image");
      odometry.addImage(rec.frame_times[k++], image);
      ++given;
    }
    odometry.flush();
    const auto dropped =
        static_cast<unsigned long long>(odometry.stats().imu_duplicate + odometry.stats().imu_out_of_order);
    std::fprintf(stderr, "stream_euroc: %d frames given, %d estimated, %llu IMU samples dropped\n", given, estimated,
                 dropped);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stream_euroc: error: %s\n", e.what());
    return 1;
  }
}
