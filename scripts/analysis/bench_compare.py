"""Means over runs per (drive, method) of two `fcvio bench` results.csv files.
usage: bench_compare.py A/results.csv LABEL_A B/results.csv LABEL_B"""
import csv
import math
import sys

KEYS = [("paper_100m_trans_pct", "paper %", 1), ("paper_100m_rot_deg_per_m", "1e-2 deg/m", 100),
        ("speed_err_rms_mps", "speed RMS m/s", 1), ("final_drift_pct", "end drift %", 1),
        ("rotation_error_end_deg", "rot end deg", 1)]


def load(path):
    out = {}
    for r in csv.DictReader(open(path)):
        if r["status"] != "ok":
            continue
        out.setdefault((r["drive"], r["method"]), []).append(r)
    return out


def mean(rows, key, scale):
    xs = [float(r[key]) * scale for r in rows if r[key] not in ("", "nan")]
    xs = [x for x in xs if math.isfinite(x)]
    return sum(xs) / len(xs) if xs else float("nan")


a, la, b, lb = load(sys.argv[1]), sys.argv[2], load(sys.argv[3]), sys.argv[4]
print("| drive | method | runs | " + " | ".join(f"{n} ({la} / {lb})" for _, n, _ in KEYS) + " |")
print("|---|---|---|" + "---|" * len(KEYS))
for key in sorted(a):
    if key not in b:
        continue
    cells = [f"{mean(a[key], k, s):.2f} / {mean(b[key], k, s):.2f}" for k, _, s in KEYS]
    print(f"| {key[0][:21]} | {key[1]} | {len(a[key])} | " + " | ".join(cells) + " |")
