#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# A Slurm job array: one array task characterizes one recording of a list
# (docs/catalog.md, "Batch characterization"):
#
#   ls /lab/recordings/batch7/*.rimu > batch7.txt
#   sbatch --array=0-$(( $(wc -l < batch7.txt) - 1 ))%8 characterize-array.sbatch \
#       batch7.txt /lab/results/batch7 postgresql://bench@lab-server/rimu B7
#
# Task N takes line N+1 of the list. Environment: RIMU (default rimu),
# RIMU_DURATION (data seconds, default 172800), RIMU_CHARACTERIZE_OPTS.
# A task that ends with 75 (the catalog unreachable) is requeued; a re-run
# task does not measure complete results again, and imports each session once.
#SBATCH --job-name=rimu-characterize
#SBATCH --cpus-per-task=1
#SBATCH --mem=2G
#SBATCH --time=60:00:00
#SBATCH --requeue
#SBATCH --output=rimu-characterize-%A_%a.log
set -uo pipefail
list=${1:?usage: characterize-array.sbatch LIST RESULTS/ DB BATCH}
results=${2:?RESULTS/ missing}
db=${3:?DB missing}
batch=${4:?BATCH missing}
task=${SLURM_ARRAY_TASK_ID:?not a Slurm array task (sbatch --array=...)}
rec=$(sed -n "$((task + 1))p" "$list")
[ -n "$rec" ] || { echo "characterize-array: $list has no line $((task + 1))" >&2; exit 1; }
name=$(basename "$rec")
name=${name%.*}
mkdir -p "$results"
# shellcheck disable=SC2086
"${RIMU:-rimu}" characterize --input "$rec" --duration "${RIMU_DURATION:-172800}" \
  --out "$results/$name" --catalog "$db" --batch "$batch" --quiet ${RIMU_CHARACTERIZE_OPTS:-}
rc=$?
if [ "$rc" -eq 75 ] && [ -n "${SLURM_ARRAY_JOB_ID:-}" ] && command -v scontrol >/dev/null; then
  scontrol requeue "${SLURM_ARRAY_JOB_ID}_${task}"
fi
exit "$rc"
