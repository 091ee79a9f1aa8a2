"""One row per run directory (OUT/DRIVE/METHOD-PATH/metrics.json) of old_new_runs.sh.
usage: summary.py OUT_DIR"""
import glob
import json
import os
import sys

print("| drive | method | feature path | paper 100 m % | paper 1e-2 deg/m | speed err RMS m/s | "
      "end drift % (IMU only %) | rotation at end deg | path m |")
print("|---|---|---|---|---|---|---|---|---|")
for f in sorted(glob.glob(os.path.join(sys.argv[1], "*", "*", "metrics.json"))):
    m = json.load(open(f))
    t, r = m["paper_100m_trans_pct"], m["paper_100m_rot_deg_per_m"]
    t, r = ("-", "-") if t is None else (f"{t:.1f}", f"{100 * r:.2f}")
    method, path = os.path.basename(os.path.dirname(f)).rsplit("-", 1)
    print(f"| {m['recording'][:21]} | {method} | {path} | {t} | {r} |"
          f" {m['speed_err_rms_mps']:.2f} | "
          f"{m['final_drift_pct']:.1f} ({m['imu_only_final_drift_pct']:.1f}) | {m['rotation_error_end_deg']:.1f} | "
          f"{m['path_length_m']:.0f} |")
