#!/usr/bin/env bash
# A palpate study in shards with GNU parallel, on this machine or several,
# then merged into the report one process would have written.
#
#   bash cluster/parallel_study.sh 4                        # 4 shards here
#   bash cluster/parallel_study.sh 4 --trials 1-40 --seed 7 # flags go to palpate trials
#   HOSTS=2/host1,2/host2 bash cluster/parallel_study.sh 8  # 8 shards on 2 hosts
#
# The first argument is the number of shards; every later one is passed to
# each `palpate trials`. The environment sets the rest:
#   SCENARIO  the scenario (default scenarios/justin_mug_study.toml)
#   OUT       the folder of the reports (default results): the shards'
#             go to OUT/shards/study_I.json, the merged one to OUT/study.json
#   THREADS   the cores each shard uses (RAYON_NUM_THREADS; default 2)
#   JOBS      shards run at once per host (default: the cores / THREADS)
#   PALPATE   the palpate binary (default: palpate on the PATH)
#   HOSTS     GNU parallel's --sshlogin list; every host needs palpate on
#             its PATH and the repository at the same path (the shards'
#             reports come back with --return)
#
# Without GNU parallel (`apt install parallel`) and without HOSTS, the
# shards run with xargs -P instead. A shard that failed can be re-run alone
# with --resume: its journal keeps the trials it finished.
set -euo pipefail
if [[ $# -lt 1 || ! $1 =~ ^[1-9][0-9]*$ ]]; then
  echo "usage: bash cluster/parallel_study.sh SHARDS [palpate trials flags...]" >&2
  exit 2
fi
SHARDS=$1
shift
SCENARIO=${SCENARIO:-scenarios/justin_mug_study.toml}
OUT=${OUT:-results}
THREADS=${THREADS:-2}
CORES=$(nproc 2>/dev/null || echo "$THREADS")
JOBS=${JOBS:-$(((CORES + THREADS - 1) / THREADS))}
PALPATE=${PALPATE:-palpate}
export RAYON_NUM_THREADS=$THREADS
mkdir -p "$OUT/shards"
shard_command=("$PALPATE" trials --scenario "$SCENARIO" --out "$OUT/shards/study_{}.json" --shard "{}/$SHARDS" "$@")
if command -v parallel >/dev/null 2>&1; then
  REMOTE=()
  if [[ -n ${HOSTS:-} ]]; then
    REMOTE=(--sshlogin "$HOSTS" --workdir "$PWD" --env RAYON_NUM_THREADS
      --return "$OUT/shards/study_{}.json")
  fi
  # -q passes each argument as it is (a --set value may hold spaces or
  # quotes); -j shards at once; each shard's table is printed as it ends.
  seq 0 $((SHARDS - 1)) | parallel -q --halt soon,fail=1 -j "$JOBS" "${REMOTE[@]}" \
    "${shard_command[@]}"
elif [[ -z ${HOSTS:-} ]]; then
  seq 0 $((SHARDS - 1)) | xargs -P "$JOBS" -I{} "${shard_command[@]}"
else
  echo "parallel_study.sh: HOSTS needs GNU parallel (apt install parallel)" >&2
  exit 2
fi
shards=()
for ((i = 0; i < SHARDS; i++)); do shards+=("$OUT/shards/study_$i.json"); done
"$PALPATE" merge --out "$OUT/study.json" "${shards[@]}"
