#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# Memory of a long `rimu record` (issue 19): the simulator serves the cube
# over a pseudo-terminal at SPEED x real time, `rimu record` records it, and
# every INTERVAL seconds of wall time one line is logged:
#   wall_s device_h rss_kib stream_bytes
# (rss_kib = VmRSS of the record process; device_h = wall time x SPEED, the
# simulator's pace: divide stream_bytes by the bytes per device second, 31 434
# for the default cube, for what was really recorded when the link stalled).
# Usage: bench/record_rss.sh RIMU OUTDIR [SPEED=200] [MINUTES=15] [INTERVAL=60]
#   bench/record_rss.sh build/release/app/cli/rimu /work/data-rec48 200 15
# At --speed 200, 15 minutes of wall time are 50 hours of device time.
set -eu
RIMU=$1 OUT=$2 SPEED=${3:-200} MINUTES=${4:-15} INTERVAL=${5:-60}
LINK=$(mktemp -u /tmp/rimu-rss-link.XXXXXX)
rm -rf "$OUT"
"$RIMU" simulate --pty --link "$LINK" --speed "$SPEED" --profile static >/dev/null 2>&1 &
SIM=$!
trap 'kill $SIM $REC 2>/dev/null || true' EXIT INT TERM
REC=
while [ ! -e "$LINK" ]; do sleep 0.1; done
"$RIMU" record --port "$LINK" --out "$OUT" --duration $((MINUTES * 60)) --quiet &
REC=$!
START=$(date +%s)
echo "# rimu record at --speed $SPEED for $MINUTES min; wall_s device_h rss_kib stream_bytes"
while kill -0 $REC 2>/dev/null; do
  NOW=$(date +%s)
  RSS=$(awk '/VmRSS/ {print $2}' /proc/$REC/status 2>/dev/null || echo 0)
  BYTES=$(stat -c %s "$OUT/stream.rimu" 2>/dev/null || echo 0)
  echo "$((NOW - START)) $(awk "BEGIN {printf \"%.2f\", ($NOW - $START) * $SPEED / 3600}") ${RSS:-0} $BYTES"
  sleep "$INTERVAL"
done
wait $REC || true
