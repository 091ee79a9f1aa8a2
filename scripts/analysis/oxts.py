"""Small helpers for the analysis scripts: KITTI OXTS reading, 3x3 rotations.

Plain python3 (no numpy). Positions follow the KITTI devkit (Mercator scaled by
cos(lat0), as datasets/kitti_oxts.cpp), attitude R = Rz(yaw) Ry(pitch) Rx(roll).
"""
import math
import os
from datetime import datetime, timezone

ER = 6378137.0
G = 9.81  # filter.imu.gravity_mps2 default


def parse_time(s):
    s = s.strip()
    date, frac = s.split(".") if "." in s else (s, "0")
    t = datetime.strptime(date, "%Y-%m-%d %H:%M:%S").replace(tzinfo=timezone.utc).timestamp()
    return t + float("0." + frac)


def drive_dir(root, drive):
    date = drive[:10]
    name = drive if drive.endswith("_sync") else drive + "_sync"
    return os.path.join(root, date, name)


def read_oxts(ddir):
    """List of dicts per packet (all packets, invalid ones flagged)."""
    times = [parse_time(l) for l in open(os.path.join(ddir, "oxts", "timestamps.txt")) if l.strip()]
    files = sorted(os.listdir(os.path.join(ddir, "oxts", "data")))
    out = []
    for t, f in zip(times, files):
        v = [float(x) for x in open(os.path.join(ddir, "oxts", "data", f)).read().split()]
        out.append({"t": t, "v": v, "valid": min(v[27], v[28], v[29]) != -1})
    scale = None
    for p in out:
        v = p["v"]
        if scale is None:
            scale = math.cos(v[0] * math.pi / 180.0)
        p["p"] = [scale * v[1] * math.pi * ER / 180.0,
                  scale * ER * math.log(math.tan((90.0 + v[0]) * math.pi / 360.0)), v[2]]
        p["R"] = rpy(v[3], v[4], v[5])
        p["vel"] = [v[7], v[6], v[10]]  # ve vn vu
        p["f"] = [v[11], v[12], v[13]]  # ax ay az (body, with gravity)
        p["w"] = [v[17], v[18], v[19]]
        p["vf"], p["vl"] = v[8], v[9]
        p["af"] = v[14]
        p["pos_acc"], p["vel_acc"] = v[23], v[24]
    return out


def first_valid(pk):
    k = 0
    while k < len(pk) and not pk[k]["valid"]:
        k += 1
    return k


def rpy(r, p, y):
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    Rz = [[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]]
    Ry = [[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]]
    Rx = [[1, 0, 0], [0, cr, -sr], [0, sr, cr]]
    return mm(Rz, mm(Ry, Rx))


def mm(A, B):
    return [[sum(A[i][k] * B[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def mv(A, x):
    return [sum(A[i][k] * x[k] for k in range(3)) for i in range(3)]


def tr(A):
    return [[A[j][i] for j in range(3)] for i in range(3)]


def add(a, b, s=1.0):
    return [a[i] + s * b[i] for i in range(3)]


def sub(a, b):
    return [a[i] - b[i] for i in range(3)]


def norm(a):
    return math.sqrt(sum(x * x for x in a))


def rot_angle(R):
    c = max(-1.0, min(1.0, (R[0][0] + R[1][1] + R[2][2] - 1.0) / 2.0))
    return math.acos(c)


def quat_to_R(qx, qy, qz, qw):
    return [[1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qz * qw), 2 * (qx * qz + qy * qw)],
            [2 * (qx * qy + qz * qw), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qx * qw)],
            [2 * (qx * qz - qy * qw), 2 * (qy * qz + qx * qw), 1 - 2 * (qx * qx + qy * qy)]]


def read_tum(path):
    rows = []
    for l in open(path):
        if l.startswith("#") or not l.strip():
            continue
        x = [float(s) for s in l.split()]
        rows.append((x[0], x[1:4], quat_to_R(*x[4:8])))
    return rows


def read_csv(path):
    lines = open(path).read().splitlines()
    head = lines[0].split(",")
    return [dict(zip(head, l.split(","))) for l in lines[1:] if l]


def rms(xs):
    return math.sqrt(sum(x * x for x in xs) / len(xs)) if xs else float("nan")
