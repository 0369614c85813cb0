#!/usr/bin/env bash
# Measures drqn-train under mpirun -np N on this machine (docs/scale-out.md): environment steps
# per second of the whole run and the replay ratio the learner kept, for N = 1 (one process,
# train.threads 2), 2 and 3 (a learner and N-1 actors, one thread each; --oversubscribe).
# The run is data/configs/cpu.yaml at the final level, without evaluations or checkpoints.
#
#   bash tools/measure-scale-out.sh [--build DIR] [--steps S] [--out DIR] [--ranks "1 2 3"]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=$root/build
steps=8000
out=$(mktemp -d /tmp/drqn-scale-out.XXXXXX)
ranks="1 2 3"
while [ $# -gt 0 ]; do
  case $1 in
    --build) build=$2; shift 2 ;;
    --steps) steps=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --ranks) ranks=$2; shift 2 ;;
    -h|--help) sed -n '2,8p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "measure-scale-out.sh: unknown option '$1' (try --help)" >&2; exit 2 ;;
  esac
done
train=$build/tools/drqn-train
[ -x "$train" ] || { echo "measure-scale-out.sh: $train not found (build first: bash tools/setup.sh --no-run)" >&2; exit 1; }
mkdir -p "$out"
cat > "$out/config.yaml" <<YAML
inherit: $root/data/configs/cpu.yaml
train:
  learning_starts: 1000
  eval_every: 0
  eval_episodes: 1
  eval_families: [random]
  checkpoint_every: 0
  max_wall_s: 0
YAML
from=$((1000 + steps / 4))  # the rate is taken once the learner updates and the actors run
echo "| N | processes | env steps/s | updates | share of the replay ratio kept |"
echo "| --- | --- | --- | --- | --- |"
for n in $ranks; do
  dir=$out/n$n
  rm -rf "$dir"
  if [ "$n" = 1 ]; then
    "$train" --config "$out/config.yaml" --out "$dir" --no-curriculum --total-steps "$steps" --quiet 2> "$dir.log"
    what="one (2 threads)"
  else
    mpirun --allow-run-as-root --oversubscribe -np "$n" "$train" --config "$out/config.yaml" --out "$dir" \
      --no-curriculum --total-steps "$steps" --threads 1 --quiet 2> "$dir.log"
    what="learner + $((n - 1)) actor(s)"
  fi
  # log.csv: env_steps (1st column), wall_s (last) of each episode.
  rate=$(awk -F, -v from="$from" 'NR > 1 && $1 >= from { if (!s) { s = $1; w = $NF } e = $1; v = $NF }
         END { if (v > w) printf "%.0f", (e - s) / (v - w); else print "-" }' "$dir/log.csv")
  updates=$(sed -n 's/.* environment steps, [0-9]* episodes, \([0-9]*\) updates.*/\1/p' "$dir.log")
  env_steps=$(sed -n 's/^env_steps: //p' "$dir/trainer_state.yaml")
  # cpu.yaml's train.updates_per_step is 0.2: the updates a run keeping it makes after learning_starts
  kept=$(awk -v u="$updates" -v s="$env_steps" 'BEGIN { printf "%.0f %%", 100 * u / ((s - 1000) * 0.2) }')
  echo "| $n | $what | $rate | $updates | $kept |"
done
