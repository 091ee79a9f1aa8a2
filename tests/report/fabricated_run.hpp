#pragma once
// A fabricated run directory in the format of runner/outputs.hpp (with the
// tau / IMU / camera-velocity columns and features.csv), and a fabricated
// bench directory, so the report can be tested without running the filter.

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "fcvio/config/config.hpp"
#include "fcvio/core/types.hpp"
#include "fcvio/io/trajectory_io.hpp"

namespace fcvio::test {

struct FabricatedRunOptions {
  std::string method = "fcvio";
  int frames = 120;
  double drift = 0.02;  ///< estimate error per metre of ground truth
};

/// A 10 Hz drive along a gentle arc at ~10 m/s in the camera's x-z plane.
inline void writeFabricatedRun(const std::filesystem::path& dir, const FabricatedRunOptions& o = {}) {
  std::filesystem::create_directories(dir);
  std::vector<Pose> gt, est;
  std::ofstream frames(dir / "frames.csv");
  frames << "t_s,kind,features,three_view,usable,inliers,rejected,median_flow_px,speed_est_mps,"
            "speed_gt_mps,speed_err_mps,pos_err_m,nees_pose,note,tau,accel_norm_mps2,gyro_norm_dps,"
            "v_cam_x_mps,v_cam_y_mps,v_cam_z_mps,road_applied,road_candidates,road_inliers,road_distance_m,"
            "road_residual_m,road_sigma_m,camera_height_est_m,camera_height_sigma_m\n";
  std::ofstream features(dir / "features.csv");
  features << "frame,t_s,track_id,u_px,v_px,confidence,noise_scale,status\n";
  for (int k = 0; k < o.frames; ++k) {
    const double t = 0.1 * k, yaw = 0.004 * k * k / o.frames;
    Pose p;
    p.q = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()));
    p.p = Eigen::Vector3d(60 * (1 - std::cos(yaw)), 0, t * 10);
    gt.push_back(p);
    Pose e = p;
    e.p += Eigen::Vector3d(o.drift * t * 10, 0, -o.drift * 5 * t);
    est.push_back(e);
    const double gyro_dps = 2 + 8 * std::sin(0.2 * t) * std::sin(0.2 * t);
    const double tau = 10 / (10 + gyro_dps * M_PI / 180);
    const int n = k == 0 ? 0 : 30 + k % 7;
    frames << 100 + t << ',' << (k == 0 ? "initialized" : "vision") << ',' << n << ',' << n - 3 << ',' << n - 4 << ','
           << n - 6 - k % 3 << ',' << 2 + k % 3 << ",3.5,10.1,10," << 0.1 * std::sin(t) << ',' << 0.05 * t << ",5.5,,"
           << tau << ',' << 9.81 + 0.3 * std::sin(t) << ',' << gyro_dps << ",0.3,0.1,10,";
    // Road: no plane on every fourth frame, a plane the gate refused on the
    // next, a used row on the others (the road columns of runner/outputs.hpp).
    const double height = 1.65 - 0.0002 * k, distance = 1.65 + 0.12 * std::sin(0.7 * t);
    const bool plane = k > 0 && k % 4 != 0, used = plane && k % 4 != 1;
    frames << (used ? 1 : 0) << ',' << (k == 0 ? 0 : 20 + k % 5) << ',' << (plane ? 12 + k % 3 : 0) << ','
           << (plane ? distance : 0.0) << ',' << (used ? distance - height : 0.0) << ',' << (used ? 0.23 : 0.0) << ','
           << height << ',' << 0.05 - 0.0001 * k << '\n';
    for (int i = 0; i < n; ++i) {
      const double u = 20 + (i * 397 + k * 13) % 1200, v = 20 + (i * 211 + k * 7) % 330;
      const char* status = i % 9 == 0 ? "rejected" : i % 11 == 0 ? "unused" : "inlier";
      features << k << ',' << 100 + t << ',' << i << ',' << u << ',' << v << ',' << 1.2 * std::abs(u - 610) / 620
               << ",2," << status << '\n';
    }
  }
  io::writeKittiPoses((dir / "groundtruth_kitti.txt").string(), gt);
  io::writeKittiPoses((dir / "trajectory_kitti.txt").string(), est);
  std::ofstream(dir / "config.yaml") << config::dumpConfig(config::defaultConfig());
  std::ofstream(dir / "metrics.json") << "{\"method\": \"" << o.method << "\", \"frames\": " << o.frames
                                      << ", \"ate_rmse_m\": 1.25, \"path_length_m\": 120}\n";
}

/// results.csv (the header of apps/bench.cpp benchCsv) and table.md for
/// `drives` x {baseline, fcvio} x `runs`.
inline void writeFabricatedBench(const std::filesystem::path& dir, int drives, int runs) {
  std::filesystem::create_directories(dir);
  std::ofstream csv(dir / "results.csv");
  csv << "drive,method,run,status,error,frames,path_length_m,paper_100m_pairs,paper_100m_trans_pct,"
         "paper_100m_rot_deg_per_m,kitti_devkit_pairs,kitti_devkit_trans_pct,"
         "kitti_devkit_rot_deg_per_m,segment_100m_pairs,segment_100m_trans_pct,"
         "segment_100m_rot_deg_per_m,ate_rmse_m,ate_sim3_rmse_m,sim3_scale,final_drift_pct,"
         "end_error_m,rotation_error_end_deg,rpe_trans_rmse_m,rpe_rot_rmse_deg,speed_err_rms_mps,"
         "speed_err_max_mps,nees_pose_mean,imu_only_final_drift_pct,imu_only_end_error_m,"
         "frames_vision,frames_standstill,frames_coasted,frames_rejected,seconds\n";
  for (int d = 0; d < drives; ++d) {
    const std::string drive = "2011_09_" + std::to_string(26 + d % 4) + "_drive_00" + std::to_string(10 + d);
    for (const std::string method : {"baseline", "fcvio"}) {
      for (int r = 0; r < runs; ++r) {
        const double t = (method == "fcvio" ? 5.0 : 7.0) + 0.5 * (d % 3) + 0.3 * r;
        csv << drive << ',' << method << ',' << r << ",ok,,400,350,300," << t << ",0.0045,0,0,0,300," << t
            << ",0.0045,2,1.9,1.01,3,4,0.5,0.1,0.05,0.2,0.5,6,40,30,390,5,3,2,1.5\n";
      }
    }
  }
  csv << "2011_09_26_drive_0099,fcvio,0,failed,\"cannot read, badly\"" << std::string(28, ',') << ",0\n";
  std::ofstream(dir / "table.md") << "## Semi-synthetic KITTI raw benchmark\n\nText & more.\n\n"
                                     "### Paper protocol\n\n| Drive | Frames | Trans. fcvio |\n|---|---:|---:|\n"
                                     "| a | 10 | 5.00 |\n| All | 10 | 5.00 |\n";
}

}  // namespace fcvio::test
