"""Do the semi-synthetic inputs agree? One KITTI drive's OXTS: accelerations
(ax ay az rotated by the OXTS attitude, plus g_w = (0,0,-9.81)) integrated from
the OXTS velocity at a window's start, against the OXTS positions (what the
features are simulated from) and the OXTS velocities; and the positions against
the velocities step by step (GPS jitter).

usage: oxts_consistency.py KITTI_RAW_ROOT DRIVE [DRIVE...]
"""
import math
import sys

from oxts import G, add, drive_dir, first_valid, mv, norm, read_oxts, rms, sub


def world_accel(p):
    return add(mv(p["R"], p["f"]), [0.0, 0.0, -G])


def integrate(pk, a, b):
    """Trapezoid from packet a to b: (position, velocity) from the OXTS p, v at a."""
    p, v = list(pk[a]["p"]), list(pk[a]["vel"])
    for k in range(a, b):
        dt = pk[k + 1]["t"] - pk[k]["t"]
        a0, a1 = world_accel(pk[k]), world_accel(pk[k + 1])
        am = [(a0[i] + a1[i]) / 2 for i in range(3)]
        p = [p[i] + v[i] * dt + (a0[i] / 3 + a1[i] / 6) * dt * dt for i in range(3)]
        v = add(v, am, dt)
    return p, v


def vel_path(pk, a, b):
    p = list(pk[a]["p"])
    for k in range(a, b):
        dt = pk[k + 1]["t"] - pk[k]["t"]
        p = [p[i] + 0.5 * (pk[k]["vel"][i] + pk[k + 1]["vel"][i]) * dt for i in range(3)]
    return p


def dist(pk, a, b):
    return sum(0.5 * (norm(pk[k]["vel"]) + norm(pk[k + 1]["vel"])) * (pk[k + 1]["t"] - pk[k]["t"])
               for k in range(a, b))


def main():
    root = sys.argv[1]
    print("| drive | packets | path m (pos / vel) | step jitter pos-vs-vel cm RMS (horiz / vert) | "
          "0.1 s step: direction deg RMS, length % RMS | accel RMS m/s^2: 2nd diff of pos vs IMU, "
          "1st diff of vel vs IMU | window | IMU-pos end err m RMS (% of dist) | IMU-vel end err m RMS (%) | "
          "pos-vs-vel m RMS (%) | IMU end vel err m/s RMS |")
    for drive in sys.argv[2:]:
        pk = read_oxts(drive_dir(root, drive))
        pk = pk[first_valid(pk):]
        n = len(pk)
        # step jitter
        jh, jv, dang, dlen = [], [], [], []
        for k in range(n - 1):
            dt = pk[k + 1]["t"] - pk[k]["t"]
            dp = sub(pk[k + 1]["p"], pk[k]["p"])
            dv = [0.5 * (pk[k]["vel"][i] + pk[k + 1]["vel"][i]) * dt for i in range(3)]
            r = sub(dp, dv)
            jh.append(math.hypot(r[0], r[1]))
            jv.append(r[2])
            if norm(dv) > 0.3:  # > 3 m/s
                c = sum(dp[i] * dv[i] for i in range(3)) / (norm(dp) * norm(dv))
                dang.append(math.degrees(math.acos(max(-1, min(1, c)))))
                dlen.append(100 * (norm(dp) / norm(dv) - 1))
        ap, av = [], []
        for k in range(1, n - 1):
            t0, t1, t2 = pk[k - 1]["t"], pk[k]["t"], pk[k + 1]["t"]
            ai = world_accel(pk[k])
            a_pos = [2 * ((pk[k + 1]["p"][i] - pk[k]["p"][i]) / (t2 - t1) -
                          (pk[k]["p"][i] - pk[k - 1]["p"][i]) / (t1 - t0)) / (t2 - t0) for i in range(3)]
            a_vel = [(pk[k + 1]["vel"][i] - pk[k - 1]["vel"][i]) / (t2 - t0) for i in range(3)]
            ap.append(norm(sub(a_pos, ai)))
            av.append(norm(sub(a_vel, ai)))
        head = (f"| {drive} | {n} | {dist_pos(pk):.1f} / {dist(pk, 0, n - 1):.1f} | {rms(jh) * 100:.1f} / "
                f"{rms(jv) * 100:.1f} | {rms(dang):.2f}, {rms(dlen):.1f} | {rms(ap):.2f}, {rms(av):.2f} |")
        for w_s in (1.0, 10.0, None):
            w = n - 1 if w_s is None else int(round(w_s * 10))
            starts = [0] if w_s is None else range(0, n - 1 - w, max(1, w // 2))
            e_pos, e_vp, e_pv, e_v, ds = [], [], [], [], []
            for a in starts:
                b = a + w
                p, v = integrate(pk, a, b)
                pv = vel_path(pk, a, b)
                e_pos.append(norm(sub(p, pk[b]["p"])))
                e_vp.append(norm(sub(p, pv)))
                e_pv.append(norm(sub(pv, pk[b]["p"])))
                e_v.append(norm(sub(v, pk[b]["vel"])))
                ds.append(dist(pk, a, b))
            if not ds:
                continue
            md = sum(ds) / len(ds)
            label = "whole" if w_s is None else f"{w_s:g} s"
            pct = lambda e: f"{rms(e):.2f} ({100 * rms(e) / md:.1f} %)" if md > 0.5 else f"{rms(e):.2f}"
            print(f"{head if label == '1 s' else '| | | | | | |'} {label} | {pct(e_pos)} | {pct(e_vp)} | "
                  f"{pct(e_pv)} | {rms(e_v):.2f} |")


def dist_pos(pk):
    return sum(norm(sub(pk[k + 1]["p"], pk[k]["p"])) for k in range(len(pk) - 1))


if __name__ == "__main__":
    main()
