"""Where does the speed (and the heading) error grow? Bins the frames of a run
on a KITTI drive by motion type, from the drive's own OXTS at each frame:
  standstill  |v| < 0.5 m/s
  turning     |yaw rate wz| > 5 deg/s
  accel/brake |d vf / dt| > 0.5 m/s^2
  high speed  |v| > 12 m/s
  constant    the rest
(first match wins), and reports per class its time, the RMS speed error, the
mean growth rate of |speed error| (d|e|/dt) and of the signed error, and the
heading-error growth (|d yaw_err|/dt, from trajectory_tum vs groundtruth_tum,
yaw about the first camera's up axis -y).

usage: motion_classes.py KITTI_RAW_ROOT DRIVE RUN_DIR [RUN_DIR...]
"""
import math
import os
import sys

from oxts import drive_dir, first_valid, mm, norm, read_csv, read_oxts, read_tum, rms, tr

CLASSES = ["standstill", "turning", "accel/brake", "high speed", "constant"]


def classify(pk):
    out = []
    for k in range(len(pk)):
        a, b = max(0, k - 1), min(len(pk) - 1, k + 1)
        along = (pk[b]["vf"] - pk[a]["vf"]) / (pk[b]["t"] - pk[a]["t"])
        s = norm(pk[k]["vel"])
        if s < 0.5:
            out.append("standstill")
        elif abs(pk[k]["w"][2]) > math.radians(5):
            out.append("turning")
        elif abs(along) > 0.5:
            out.append("accel/brake")
        elif s > 12:
            out.append("high speed")
        else:
            out.append("constant")
    return out


def yaw_error(R_est, R_gt):
    """Heading error (deg) of the camera in the first camera frame: rotation of
    the error R_est R_gt^T about the up axis -y (small roll/pitch)."""
    E = mm(R_est, tr(R_gt))
    # rotation about y: E ~ Ry(psi); psi = atan2(E[0][2], E[0][0]); about -y flips the sign
    return -math.degrees(math.atan2(E[0][2] - E[2][0], E[0][0] + E[2][2]))


def unwrap(xs):
    out, off = [], 0.0
    for i, x in enumerate(xs):
        if i and x + off - out[-1] > 180:
            off -= 360
        elif i and x + off - out[-1] < -180:
            off += 360
        out.append(x + off)
    return out


def main():
    root, drive, runs = sys.argv[1], sys.argv[2], sys.argv[3:]
    pk = read_oxts(drive_dir(root, drive))
    pk = pk[first_valid(pk):]
    cls = classify(pk)
    print(f"\n{drive}: {len(pk)} frames, {pk[-1]['t'] - pk[0]['t']:.1f} s, mean speed "
          f"{sum(norm(p['vel']) for p in pk) / len(pk):.1f} m/s")
    print("| run | class | time s (%) | speed err RMS m/s | d|e|/dt m/s per s | de/dt m/s per s | "
          "|d yaw err|/dt deg/s | d yaw err/dt deg/s |")
    print("|---|---|---|---|---|---|---|---|")
    for run in runs:
        fr = read_csv(os.path.join(run, "frames.csv"))
        est, gt = read_tum(os.path.join(run, "trajectory_tum.txt")), read_tum(os.path.join(run, "groundtruth_tum.txt"))
        e = [float(r["speed_err_mps"]) for r in fr]
        t = [float(r["t_s"]) for r in fr]
        ye = unwrap([yaw_error(a[2], b[2]) for a, b in zip(est, gt)])
        acc = {c: [0.0, [], 0.0, 0.0, 0.0, 0.0] for c in CLASSES}
        for k in range(1, min(len(fr), len(cls))):
            dt = t[k] - t[k - 1]
            a = acc[cls[k]]
            a[0] += dt
            a[1].append(e[k])
            a[2] += abs(e[k]) - abs(e[k - 1])
            a[3] += e[k] - e[k - 1]
            a[4] += abs(ye[k] - ye[k - 1])
            a[5] += ye[k] - ye[k - 1]
        total = sum(a[0] for a in acc.values())
        name = os.path.basename(os.path.normpath(run))
        for c in CLASSES + ["all"]:
            if c == "all":
                a = [total, e[1:], abs(e[-1]), e[-1], sum(abs(ye[k] - ye[k - 1]) for k in range(1, len(ye))), ye[-1]]
            else:
                a = acc[c]
            if a[0] <= 0:
                continue
            print(f"| {name} | {c} | {a[0]:.1f} ({100 * a[0] / total:.0f} %) | {rms(a[1]):.2f} | {a[2] / a[0]:+.3f} | "
                  f"{a[3] / a[0]:+.3f} | {a[4] / a[0]:.3f} | {a[5] / a[0]:+.4f} |")
        print(f"| {name} | end | | final speed err {e[-1]:+.2f} m/s | | | | final yaw err {ye[-1]:+.1f} deg |")


if __name__ == "__main__":
    main()
