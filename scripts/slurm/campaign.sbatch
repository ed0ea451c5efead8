#!/usr/bin/env bash
#SBATCH --job-name=maintbot-campaign
#SBATCH --cpus-per-task=1
# One shard of a maintbot campaign per task of a Slurm job array (issue 23):
#   sbatch --array=0-$((N-1)) scripts/slurm/campaign.sbatch OUT RUN-ARGS...
# Task i runs `maintbot run RUN-ARGS --shard i/N --out OUT/shard-i --resume`: a task that died
# (or was requeued) and is run again keeps its finished trials and runs only the rest.
# `maintbot merge OUT/shard-* --out OUT/merged` (scripts/slurm/merge.sbatch) puts them together;
# scripts/slurm/submit-campaign submits both, the merge depending on the array.
# N is the array's size (SLURM_ARRAY_TASK_MAX + 1) unless MAINTBOT_SHARDS says it, as it must
# when one task is submitted again alone (--array=i). MAINTBOT is the binary (default: maintbot on
# PATH). Trials that fail are a result, not a failed job: exit 1 of maintbot run counts as done.
set -euo pipefail
out=${1:?usage: sbatch --array=0-(N-1) campaign.sbatch OUT RUN-ARGS...}
shift
: "${SLURM_ARRAY_TASK_ID:?campaign.sbatch runs as a task of a job array (sbatch --array=0-(N-1))}"
n=${MAINTBOT_SHARDS:-$((SLURM_ARRAY_TASK_MAX + 1))}
i=$SLURM_ARRAY_TASK_ID
dir=$out/shard-$i
mkdir -p "$dir"
echo "Slurm job ${SLURM_ARRAY_JOB_ID}_${i} (job id ${SLURM_JOB_ID}) on $(hostname), shard $i/$n" \
  > "$dir/slurm-job.txt"
status=0
"${MAINTBOT:-maintbot}" run "$@" --shard "$i/$n" --out "$dir" --resume --progress lines || status=$?
if ((status > 1)); then exit "$status"; fi
