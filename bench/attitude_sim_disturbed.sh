#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The simulator's counterpart of BROAD's disturbed trials (docs/attitude.md):
# the flight profile with one disturbance each (rimu simulate --disturb), board
# b1 alone (one consumer IMU, as BROAD's), its accelerometer bias calibrated
# out; the ESKF online and smoothed, scored against the simulator's truth with
# BROAD's metric by bench/broad_score.py.
#   bench/attitude_sim_disturbed.sh RIMU OUTDIR [SEED]
set -euo pipefail
rimu=${1:?usage: $0 RIMU OUTDIR [SEED]}
out=${2:?usage: $0 RIMU OUTDIR [SEED]}
seed=${3:-3}
here=$(cd "$(dirname "$0")" && pwd)
py=$(command -v /usr/bin/python3 || command -v python3)
mkdir -p "$out/online" "$out/smoothed"
# The default cube with every accelerometer turn-on bias zero (what rimu calibrate removes).
"$rimu" simulate --print-config | "$py" -c '
import json, sys
c = json.load(sys.stdin)
for b in c["boards"]:
    b["acc"]["bias"] = [0, 0, 0]
json.dump(c, sys.stdout)' > "$out/config.json"
scenarios=(
  "00_undisturbed:"
  "01_disturbed_tapping:tap@20+100:10,1"
  "02_disturbed_vibration:vibration@20+100:2,83"
  "03_disturbed_stationary_magnet:magnet@40+20:30"
  "04_disturbed_attached_magnet:attached-magnet@30+80:15"
  "05_disturbed_field_drift:field-drift@10+100:5"
)
for s in "${scenarios[@]}"; do
  name=${s%%:*}
  spec=${s#*:}
  args=()
  [ -n "$spec" ] && args=(--disturb "$spec")
  "$rimu" simulate --config "$out/config.json" --profile flight --seed "$seed" "${args[@]}" \
    --truth "$out/$name.truth.csv" --out "$out/$name.rimu" > /dev/null
  "$rimu" attitude --input "$out/$name.rimu" --source b1 --output "$out/online/$name.csv" > /dev/null
  "$rimu" attitude --input "$out/$name.rimu" --source b1 --smooth --output "$out/smoothed/$name.csv" > /dev/null
done
echo "online:"
"$py" "$here/broad_score.py" score "$out" "$out/online" --json "$out/online.json"
echo "smoothed:"
"$py" "$here/broad_score.py" score "$out" "$out/smoothed" --json "$out/smoothed.json"
