#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# Renders a screenshot of each RIMU Station view under Xvfb (software
# rendering) into docs/images/station-<view>.png, on the demo device.
#   docs/screenshots.sh [BUILD_DIR]      (default build/release)
# Needs xvfb-run and ImageMagick's `import` (Debian: xvfb, imagemagick).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../build/release}
station=$build/app/station/rimu-station
out=$here/images
[ -x "$station" ] || { echo "screenshots.sh: no $station (build rimu-station first)" >&2; exit 1; }
command -v xvfb-run >/dev/null || { echo "screenshots.sh: xvfb-run missing (apt-get install xvfb)" >&2; exit 1; }
command -v import >/dev/null || { echo "screenshots.sh: import missing (apt-get install imagemagick)" >&2; exit 1; }
mkdir -p "$out"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# shot VIEW SECONDS ARGS...: start the station, wait, grab the screen, stop it.
shot() {
  view=$1; wait_s=$2; shift 2
  xvfb-run -a -s "-screen 0 1600x1000x24" sh -c '
    st=$0; dir=$1; view=$2; w=$3; png=$4; shift 4
    case $view in mounting) ;; *) set -- --view "$view" "$@" ;; esac  # a tool, not a tab
    "$st" --settings "$dir/$view.ini" "$@" &
    pid=$!
    sleep "$w"
    import -window root "$png"
    kill $pid; wait $pid || true
  ' "$station" "$tmp" "$view" "$wait_s" "$out/station-$view.png" "$@"
  echo "wrote $out/station-$view.png"
}

shot live 8 --demo
shot characterization 40 --demo --profile static --speed 200 --characterize 2
# A weight table computed from the reference Allan JSON, opened in the weights view.
"$build/app/cli/rimu" weights "$here/../tests/data/fusion/allan-cube.json" --method inverse-variance \
  --out "$tmp/weights.json" >/dev/null
shot weights 3 --demo --weights "$tmp/weights.json"
shot psd 12 --demo --speed 4
# The tumble profile turns the cube through 21 poses: the coverage map fills, the fits pass.
shot magcal 20 --demo --profile tumble --speed 20
# Two minutes of the flight against the AHRS.
shot attitude 20 --demo --speed 8
# The mounting wizard over the turntable profile (the cube turns about each axis).
shot mounting 25 --demo --profile turntable --speed 4 --tool mounting

# The catalog view on a catalog the CLI fills from the reference Allan JSON:
# two sessions of one batch (board b5 is the outlier), a second batch, a
# calibration; the view opens it from its settings.
rimu=$build/app/cli/rimu
db=$tmp/catalog.sqlite
data=$here/../tests/data/fusion
"$rimu" catalog import "$data/allan-cube.json" --batch B2026-11 --db "$db" >/dev/null
"$rimu" catalog import "$data/allan-cube.json" --batch B2026-11 --kind characterization --db "$db" >/dev/null
"$rimu" catalog import "$data/allan-cube.json" --batch B2026-12 --serial b1=ST-1201,b2=ST-1202,b3=ST-1203,b4=ST-1204,b5=ST-1205,b6=ST-1206 --db "$db" >/dev/null
printf '{"format": "rimu-calibration", "version": 1, "reference": "stim", "source": "tumble.rimu", "boards": [{"id": "b1", "latency_ms": 2}]}\n' >"$tmp/cal.json"
"$rimu" catalog import-calibration "$tmp/cal.json" --cube CUBE-01 --session 1 --db "$db" >/dev/null
printf '[catalog]\nlocation=%s\n' "$db" >"$tmp/catalog.ini"
shot catalog 6
