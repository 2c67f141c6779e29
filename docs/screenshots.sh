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
    "$st" --settings "$dir/$view.ini" --view "$view" "$@" &
    pid=$!
    sleep "$w"
    import -window root "$png"
    kill $pid; wait $pid || true
  ' "$station" "$tmp" "$view" "$wait_s" "$out/station-$view.png" "$@"
  echo "wrote $out/station-$view.png"
}

shot live 8 --demo
shot characterization 40 --demo --profile static --speed 200 --characterize 2
shot weights 3 --demo
shot psd 12 --demo --speed 4
