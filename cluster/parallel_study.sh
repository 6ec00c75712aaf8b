#!/usr/bin/env bash
# A palpate study in shards with GNU parallel, on this machine or several,
# then merged into the report one process would have written.
#
#   bash cluster/parallel_study.sh 4                       # 4 shards here
#   HOSTS=2/host1,2/host2 bash cluster/parallel_study.sh 8 # 8 shards on 2 hosts
#
# Every host needs palpate on its PATH and the repository at the same path
# (the shards' reports come back with --return). A shard that failed can be
# re-run alone with --resume: its journal keeps the trials it finished.
set -euo pipefail
SHARDS=${1:-4}
SCENARIO=${SCENARIO:-scenarios/justin_mug_study.toml}
mkdir -p results/shards
# Each shard runs its trials on every core it has (rayon); one shard per
# 2 cores is a good share. -j sets how many shards run at once per host.
REMOTE=()
if [[ -n ${HOSTS:-} ]]; then
  REMOTE=(--sshlogin "$HOSTS" --workdir "$PWD" --return "results/shards/study_{}.json")
fi
seq 0 $((SHARDS - 1)) | parallel --halt soon,fail=1 "${REMOTE[@]}" \
  palpate trials --scenario "$SCENARIO" --shard "{}/$SHARDS" \
  --out "results/shards/study_{}.json" "$@"
palpate merge --out results/study.json results/shards/study_*.json
