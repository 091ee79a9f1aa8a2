"""Heading budget of one run: the filter's yaw error against the gyro-only yaw
error (imu_only_tum: the same noisy IMU integrated from the true start, true
biases 0) and against what its estimated gyroscope bias explains,
    yaw_bias(t) = -integral of (up . R_w_i bg_est) dt
(the filter integrates w - bg_est; the injected noise has no bias and the
recorded OXTS rates have next to none, see the gyro-only column). The rest
(yaw error - gyro-only - yaw_bias) is what the vision updates did to the yaw
beyond the bias. Also the estimated bias itself.

usage: heading_budget.py KITTI_RAW_ROOT DRIVE RUN_DIR [EVERY_S]
"""
import math
import os
import sys

from motion_classes import unwrap, yaw_error
from oxts import drive_dir, first_valid, mv, read_csv, read_oxts, read_tum


def main():
    root, drive, run = sys.argv[1], sys.argv[2], sys.argv[3]
    every = float(sys.argv[4]) if len(sys.argv) > 4 else 30.0
    pk = read_oxts(drive_dir(root, drive))
    pk = pk[first_valid(pk):]
    fr = read_csv(os.path.join(run, "frames.csv"))
    est, gt = read_tum(os.path.join(run, "trajectory_tum.txt")), read_tum(os.path.join(run, "groundtruth_tum.txt"))
    imu = read_tum(os.path.join(run, "imu_only_tum.txt"))
    ye = unwrap([yaw_error(a[2], b[2]) for a, b in zip(est, gt)])
    yi = unwrap([yaw_error(a[2], b[2]) for a, b in zip(imu, gt)])
    t0 = float(fr[0]["t_s"])
    print(f"{drive} {os.path.basename(os.path.normpath(run))}")
    print("| t s | yaw err filter deg | gyro only deg | from bg_est deg | rest (updates) deg | bg_est up deg/s | "
          "bg_est x, y deg/s |")
    print("|---|---|---|---|---|---|---|")
    yb, next_t = 0.0, 0.0
    n = min(len(fr), len(pk), len(est))
    for k in range(n):
        r = fr[k]
        bg = [float(r[c]) if r[c] else 0.0 for c in ("bg_x_radps", "bg_y_radps", "bg_z_radps")]
        up = mv(pk[k]["R"], bg)[2]  # world-up component of the body-frame bias
        if k > 0:
            yb -= math.degrees(up) * (float(r["t_s"]) - float(fr[k - 1]["t_s"]))
        t = float(r["t_s"]) - t0
        if t >= next_t or k == n - 1:
            next_t += every
            print(f"| {t:.0f} | {ye[k]:+.2f} | {yi[k]:+.2f} | {yb:+.2f} | {ye[k] - yi[k] - yb:+.2f} | "
                  f"{math.degrees(up):+.4f} | {math.degrees(bg[0]):+.4f}, {math.degrees(bg[1]):+.4f} |")


if __name__ == "__main__":
    main()
