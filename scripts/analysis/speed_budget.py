"""Speed-error budget of one run (frames.csv with the ba/bg/verr columns): the
attitude error in the true IMU frame (from trajectory_tum vs groundtruth_tum and
camera.T_cam_imu of config.yaml), the acceleration error the prediction makes
from it and from the estimated accelerometer bias,
    e_a = dtheta x f - ba_est   (f: the drive's OXTS specific force),
integrated (with the body-frame transport -w x verr) and compared with the
forward velocity error the run shows. What the prediction does not explain is
done by the vision updates. Also the gyro bias and the roll/pitch/yaw errors.

usage: speed_budget.py KITTI_RAW_ROOT DRIVE RUN_DIR [EVERY_N_S]
"""
import math
import os
import re
import sys

from oxts import drive_dir, first_valid, mm, read_csv, read_oxts, read_tum, tr


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def small_log(E):
    """Rotation vector of E (small angles are enough here, exact up to ~90 deg)."""
    ang = math.acos(max(-1.0, min(1.0, (E[0][0] + E[1][1] + E[2][2] - 1) / 2)))
    v = [E[2][1] - E[1][2], E[0][2] - E[2][0], E[1][0] - E[0][1]]
    s = math.sin(ang)
    k = ang / (2 * s) if s > 1e-9 else 0.5
    return [k * x for x in v]


def t_cam_imu(run):
    text = open(os.path.join(run, "config.yaml")).read()
    m = re.search(r"T_cam_imu:\s*\[([^\]]*)\]", text)
    x = [float(s) for s in m.group(1).replace("\n", " ").split(",")]
    return [[x[0], x[1], x[2]], [x[4], x[5], x[6]], [x[8], x[9], x[10]]]


def main():
    root, drive, run = sys.argv[1], sys.argv[2], sys.argv[3]
    every = float(sys.argv[4]) if len(sys.argv) > 4 else 20.0
    pk = read_oxts(drive_dir(root, drive))
    pk = pk[first_valid(pk):]
    fr = read_csv(os.path.join(run, "frames.csv"))
    est, gt = read_tum(os.path.join(run, "trajectory_tum.txt")), read_tum(os.path.join(run, "groundtruth_tum.txt"))
    R_c_i = t_cam_imu(run)
    R_i_c = tr(R_c_i)
    g = lambda r, c: float(r[c]) if r[c] else 0.0
    pred = [0.0, 0.0, 0.0]
    t0 = float(fr[0]["t_s"])
    print(f"{drive} {os.path.basename(os.path.normpath(run))}")
    print("| t s | speed m/s | verr fwd m/s (run) | from prediction: attitude + ba | of which ba | pitch err deg | "
          "roll err deg | yaw err deg | ba_x est | bg_z est deg/s |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    from_ba = 0.0
    next_t = 0.0
    n = min(len(fr), len(pk), len(est))
    for k in range(n):
        r = fr[k]
        Eb = mm(R_i_c, mm(mm(tr(gt[k][2]), est[k][2]), R_c_i))  # R_gt^T R_est in the IMU frame
        dth = small_log(Eb)
        ba = [g(r, "ba_x_mps2"), g(r, "ba_y_mps2"), g(r, "ba_z_mps2")]
        if k > 0:
            dt = float(r["t_s"]) - float(fr[k - 1]["t_s"])
            f, w = pk[k]["f"], pk[k]["w"]
            ea = [a - b for a, b in zip(cross(dth, f), ba)]
            tp = cross(w, pred)
            pred = [pred[i] + dt * (ea[i] - tp[i]) for i in range(3)]
            from_ba -= dt * ba[0]
        t = float(r["t_s"]) - t0
        if t >= next_t or k == n - 1:
            next_t += every
            print(f"| {t:.0f} | {g(r, 'speed_gt_mps'):.1f} | {g(r, 'verr_x_mps'):+.2f} | {pred[0]:+.2f} | "
                  f"{from_ba:+.2f} | {math.degrees(dth[1]):+.2f} | {math.degrees(dth[0]):+.2f} | "
                  f"{math.degrees(dth[2]):+.2f} | {ba[0]:+.3f} | {math.degrees(g(r, 'bg_z_radps')):+.3f} |")


if __name__ == "__main__":
    main()
