#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Characterizes every recording of a folder on one machine with GNU parallel
# (Debian: parallel), JOBS at a time, each into its own results directory and
# into the catalog (docs/catalog.md, "Batch characterization").
#
#   characterize-parallel.sh RECORDINGS/ RESULTS/ DB BATCH [JOBS]
#
# DB is an SQLite file or postgresql://USER@HOST/DB. Environment: RIMU (the
# program, default rimu), RIMU_DURATION (data seconds, default 172800),
# RIMU_CHARACTERIZE_OPTS (more options, e.g. --no-warmup).
# Safe to run again: complete results are not measured again and sessions are
# imported once. Jobs that end with 75 (the catalog unreachable) are retried
# twice; the exit status is the number of jobs that failed (GNU parallel).
set -euo pipefail
recordings=${1:?usage: characterize-parallel.sh RECORDINGS/ RESULTS/ DB BATCH [JOBS]}
results=${2:?RESULTS/ missing}
db=${3:?DB missing}
batch=${4:?BATCH missing}
jobs=${5:-$(nproc)}
rimu=${RIMU:-rimu}
mkdir -p "$results"
shopt -s nullglob
files=("$recordings"/*.rimu)
[ ${#files[@]} -gt 0 ] || { echo "characterize-parallel.sh: no *.rimu in $recordings" >&2; exit 1; }
# {/.}: the recording's name without folder and suffix: one results
# directory per recording. --retries: GNU parallel runs a failed job again.
# shellcheck disable=SC2086
exec parallel --will-cite --jobs "$jobs" --retries 3 --halt never \
  "$rimu" characterize --input {} --duration "${RIMU_DURATION:-172800}" \
  --out "$results"/{/.} --catalog "$db" --batch "$batch" --quiet ${RIMU_CHARACTERIZE_OPTS:-} \
  ::: "${files[@]}"
