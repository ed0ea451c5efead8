#!/usr/bin/env bash
#SBATCH --job-name=maintbot-merge
#SBATCH --cpus-per-task=1
# Merges the N shard outputs of a campaign (campaign.sbatch) into OUT/merged/report.{json,html}:
#   sbatch --dependency=afterany:ARRAY_JOB_ID scripts/slurm/merge.sbatch OUT N
# afterany, not afterok: when a shard died, the merge still runs and names every missing trial
# (exit 2) instead of waiting forever; run that shard again and merge again.
set -euo pipefail
out=${1:?usage: merge.sbatch OUT N}
n=${2:?usage: merge.sbatch OUT N}
dirs=()
for ((i = 0; i < n; ++i)); do dirs+=("$out/shard-$i"); done
status=0
"${MAINTBOT:-maintbot}" merge "${dirs[@]}" --out "$out/merged" || status=$?
if ((status > 1)); then exit "$status"; fi
