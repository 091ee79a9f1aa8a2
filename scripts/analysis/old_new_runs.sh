#!/bin/sh
# Runs baseline and fcvio (run 0, true start) on the diagnosis drives with the
# old feature path (semi_synthetic.path: positions) and the new (velocity);
# one run at a time, niced. usage: old_new_runs.sh OUT_DIR [DRIVE...]
set -e
out=$1; shift
drives=${*:-"2011_09_26_drive_0022 2011_09_26_drive_0005 2011_09_26_drive_0019 2011_09_30_drive_0027 2011_09_30_drive_0020 2011_10_03_drive_0034"}
root=/work/shared/data/kitti_raw
mkdir -p "$out"
printf 'semi_synthetic:\n  path: positions\n' > "$out/positions.yaml"
for d in $drives; do
  for m in baseline fcvio; do
    for p in positions velocity; do
      cfg=""; [ $p = positions ] && cfg="--config $out/positions.yaml"
      nice -n 15 build/apps/fcvio run --dataset kitti --path $root --drive $d --method $m $cfg \
        --out "$out/$d/$m-$p" -q --no-report > /dev/null 2>&1
    done
  done
done
