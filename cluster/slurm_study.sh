#!/usr/bin/env bash
# A palpate study as a Slurm array job: one array task per shard, each
# writing its own report; merge them when the array is done.
#
#   sbatch --array=0-9 cluster/slurm_study.sh           # 10 shards
#   # when every task has finished:
#   palpate merge --out results/study.json results/shards/study_*.json
#
# Run sbatch from the repository's root (the scenario is found from there).
# Each task's log is palpate-study_JOB_TASK.log in that directory: Slurm
# opens --output before the script runs and creates no directory for it.
# SLURM_ARRAY_TASK_COUNT is set by Slurm; shards are numbered from 0, as
# array task ids here. A task that is preempted or killed can be re-run with
# the same command plus --resume: its journal (study_I.jsonl) keeps every
# trial it finished.
#SBATCH --job-name=palpate-study
#SBATCH --cpus-per-task=2
#SBATCH --mem=4G
#SBATCH --time=01:00:00
#SBATCH --output=palpate-study_%A_%a.log
set -euo pipefail
SCENARIO=${SCENARIO:-scenarios/justin_mug_study.toml}
# Each trial is single-threaded inside; the shard runs as many trials at
# once as the cores the task was given.
export RAYON_NUM_THREADS=${SLURM_CPUS_PER_TASK:-2}
mkdir -p results/shards
OUT=results/shards/study_${SLURM_ARRAY_TASK_ID}.json
RESUME=()
if [[ -f ${OUT%.json}.jsonl && ! -f $OUT ]]; then RESUME=(--resume); fi
# Progress goes to the log as a plain line every 15 s (stderr is no terminal).
palpate trials --scenario "$SCENARIO" \
  --shard "${SLURM_ARRAY_TASK_ID}/${SLURM_ARRAY_TASK_COUNT}" \
  --out "$OUT" "${RESUME[@]}" "$@"
