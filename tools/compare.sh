#!/usr/bin/env bash
# Trains and evaluates the paper's comparisons side by side (docs/training.md, "Baselines").
#
#   bash tools/compare.sh [options] [METHOD ...]
#
# METHOD (default: all): drqn (cpu.yaml), dqn3, ppo3, drqn-no-lstm, drqn-no-curriculum,
# drqn-2d, drqn-r2d2 (each trained with data/configs/<config>.yaml into OUT/<method>), and dwa,
# greedy (built-in policies, evaluated only).
#
# For each trained method: drqn-train into OUT/<method> (resumed until the budget is reached,
# so that the train.max_wall_s cap only splits the run), then
#   drqn-eval --model OUT/<method>/model.bin --scenario all --json OUT/<method>/scenarios.json
# with seeds 0..EPISODES-1. Then OUT/comparison.md (Tables 2-4 of the paper beside its numbers,
# the 2D-input DRQN, R2D2 replay, DWA and the straight-to-goal policy on all three scenarios, the
# training budgets) and the Fig. 4-style curves OUT/fig4_methods.png, OUT/fig4_ablations.png and
# OUT/fig_variants.png (drqn-plot). Methods whose results are missing are left out.
#
# Options:
#   --out DIR            output directory (default: runs)
#   --build DIR          build directory holding tools/drqn-{train,eval,plot} (default: build)
#   --episodes N         evaluation episodes per scenario (default: 200, DESIGN.md)
#   --use METHOD=MODEL   evaluate MODEL for METHOD instead of training it (e.g.
#                        drqn=data/models/drqn.bin)
#   --no-train           only evaluate and tabulate what OUT already holds
#   --dwa-config FILE    DWA parameters (default: DwaConfig's, docs/training.md)
#   --threads N          worker threads of drqn-train and drqn-eval (default: 2)
#   --budget N           environment steps of every trained method (default: the steps of
#                        OUT/drqn's run when it exists, so that every method gets the DRQN's
#                        budget; else each configuration's train.total_env_steps)
#   --steps N            tiny budget for trying the pipeline: N environment steps per method
#                        (also caps learning_starts, the PPO rollout and the held-out
#                        evaluations); not for results
#   --eval-episodes N    held-out episodes per evaluation during training (with --steps)
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
out=runs
build=$root/build
episodes=200
threads=2
steps=
budget=
eval_episodes=
dwa_config=
train=1
declare -A use=()
methods=()

die() { echo "compare.sh: $*" >&2; exit 1; }
while [ $# -gt 0 ]; do
  case $1 in
    --out) out=${2:?--out needs a directory}; shift ;;
    --build) build=${2:?--build needs a directory}; shift ;;
    --episodes) episodes=${2:?--episodes needs a number}; shift ;;
    --threads) threads=${2:?--threads needs a number}; shift ;;
    --steps) steps=${2:?--steps needs a number}; shift ;;
    --budget) budget=${2:?--budget needs a number}; shift ;;
    --eval-episodes) eval_episodes=${2:?--eval-episodes needs a number}; shift ;;
    --dwa-config) dwa_config=${2:?--dwa-config needs a file}; shift ;;
    --use) [[ ${2:-} == *=* ]] || die "--use needs METHOD=MODEL"; use[${2%%=*}]=${2#*=}; shift ;;
    --no-train) train=0 ;;
    -h|--help) sed -n '2,30p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) die "unknown option '$1' (try --help)" ;;
    *) methods+=("$1") ;;
  esac
  shift
done
for n in "$episodes" "$threads" ${steps:+"$steps"} ${budget:+"$budget"} ${eval_episodes:+"$eval_episodes"}; do
  [[ $n =~ ^[1-9][0-9]*$ ]] || die "'$n' is not a positive integer"
done

all=(drqn dqn3 ppo3 drqn-no-lstm drqn-no-curriculum drqn-2d drqn-r2d2 dwa greedy)
[ ${#methods[@]} -gt 0 ] || methods=("${all[@]}")
config_of() {
  case $1 in
    drqn) echo "$root/data/configs/cpu.yaml" ;;
    dqn3|ppo3|drqn-no-lstm|drqn-no-curriculum|drqn-2d|drqn-r2d2) echo "$root/data/configs/$1.yaml" ;;
    dwa|greedy) echo "" ;;
    *) return 1 ;;
  esac
}
for m in "${methods[@]}" "${!use[@]}"; do
  config_of "$m" > /dev/null || die "unknown method '$m' (${all[*]})"
done
for m in "${!use[@]}"; do [ -f "${use[$m]}" ] || die "${use[$m]}: no such model file"; done
[ -z "$dwa_config" ] || [ -f "$dwa_config" ] || die "$dwa_config: no such file"
for t in drqn-train drqn-eval drqn-plot; do
  [ -x "$build/tools/$t" ] || die "$build/tools/$t is missing (build the tools first)"
done
mkdir -p "$out/logs"

# Ctrl-C: drqn-train writes its checkpoint and exits; then stop instead of resuming.
trap 'echo "compare.sh: interrupted (runs resume with the same command)" >&2; exit 130' INT TERM

# yaml_value FILE SECTION KEY: a scalar of a two-level map in our config layout ("  key: v").
yaml_value() {
  awk -v sec="$2" -v key="$3" '
    /^[^ #][^:]*:/ { cur = $1; sub(":", "", cur) }
    cur == sec && $1 == key ":" { print $2; exit }' "$1"
}

# The tiny-budget copy of a configuration (--steps).
tiny_config() {
  local src=$1 dst=$2 envs rollout mb
  envs=$(yaml_value "$src" train num_envs); envs=${envs:-8}
  rollout=$(( steps / (2 * envs) )); [ $rollout -ge 1 ] || rollout=1
  mb=$(yaml_value "$src" ppo minibatch)
  sed -E -e "s/^(  total_env_steps:).*/\1 $steps/" \
         -e "s/^(  eval_every:).*/\1 $steps/" \
         -e "s/^(  checkpoint_every:).*/\1 $steps/" \
         ${eval_episodes:+-e "s/^(  eval_episodes:).*/\1 $eval_episodes/"} "$src" |
    awk -v half=$(( steps / 2 )) -v rollout=$rollout -v mb="${mb:-0}" -v envs="$envs" '
      /^  learning_starts:/ { if ($2 > half) $0 = "  learning_starts: " half }
      /^  rollout_steps:/   { if ($2 > rollout) $0 = "  rollout_steps: " rollout }
      /^  minibatch:/       { if ($2 > rollout * envs) $0 = "  minibatch: " rollout * envs }
      { print }' > "$dst"
}

env_steps_of() {  # steps reached by the run in $1 (0 if none)
  local s=
  [ -f "$1/trainer_state.yaml" ] && s=$(awk '$1 == "env_steps:" { print $2; exit }' "$1/trainer_state.yaml")
  echo "${s:-0}"
}

train_method() {
  local m=$1 cfg dir total before after
  cfg=$(config_of "$m")
  dir=$out/$m
  # The resolved configuration (inherit: merged), which the awk readers below can read.
  "$build/tools/drqn-train" --config "$cfg" --print-config > "$out/logs/$m.resolved.yaml" ||
    die "$m: cannot read $cfg"
  cfg=$out/logs/$m.resolved.yaml
  if [ -n "$steps" ]; then
    tiny_config "$cfg" "$out/logs/$m.tiny.yaml"
    cfg=$out/logs/$m.tiny.yaml
  fi
  total=$(yaml_value "$cfg" train total_env_steps)
  if [ -n "$budget" ] && [ -z "$steps" ]; then total=$budget; fi
  before=$(env_steps_of "$dir")
  if [ "$m" = drqn ] && [ -z "$budget" ] && [ -z "$steps" ]; then
    # The DRQN without --budget: one run under its own train.max_wall_s (the shipped model's
    # recipe); its steps become every other method's budget.
    if [ "$before" -eq 0 ]; then
      echo "== drqn: drqn-train $(basename "$cfg") -> $dir" >&2
      "$build/tools/drqn-train" --config "$cfg" --out "$dir" --threads "$threads" \
        2>> "$out/logs/drqn.train.log" || die "drqn: drqn-train failed (see $out/logs/drqn.train.log)"
    fi
    return 0
  fi
  while [ "$before" -lt "$total" ]; do
    local resume=()
    [ -f "$dir/checkpoint.bin" ] && resume=(--resume)
    echo "== $m: drqn-train $(basename "$cfg") ${resume[*]} ($before/$total steps) -> $dir" >&2
    "$build/tools/drqn-train" --config "$cfg" --out "$dir" --threads "$threads" --total-steps "$total" "${resume[@]}" \
      2>> "$out/logs/$m.train.log" || die "$m: drqn-train failed (see $out/logs/$m.train.log)"
    after=$(env_steps_of "$dir")
    [ "$after" -gt "$before" ] || die "$m: no progress at $after steps (see $out/logs/$m.train.log)"
    before=$after
  done
}

evaluate_method() {
  local m=$1 dir=$out/$1 args=()
  case $m in
    dwa) args=(--policy dwa ${dwa_config:+--dwa-config "$dwa_config"}) ;;
    greedy) args=(--policy greedy) ;;
    *)
      local model=${use[$m]:-$dir/model.bin}
      [ -f "$model" ] || { echo "== $m: no $model, not evaluated" >&2; return 0; }
      args=(--model "$model") ;;
  esac
  mkdir -p "$dir"
  echo "== $m: drqn-eval ${args[*]} --scenario all --episodes $episodes" >&2
  "$build/tools/drqn-eval" "${args[@]}" --scenario all --episodes "$episodes" --seed 0 \
    --threads "$threads" --quiet --json "$dir/scenarios.json" > "$out/logs/$m.eval.txt" \
    2>> "$out/logs/$m.eval.log" || die "$m: drqn-eval failed (see $out/logs/$m.eval.log)"
}

for m in "${methods[@]}"; do
  if [ -z "$budget" ] && [ -z "$steps" ] && [ "$m" != drqn ] && [ "$(env_steps_of "$out/drqn")" -gt 0 ]; then
    budget=$(env_steps_of "$out/drqn")
    echo "== budget: $budget environment steps per method (the DRQN run in $out/drqn)" >&2
  fi
  if [ $train = 1 ] && [ -n "$(config_of "$m")" ] && [ -z "${use[$m]:-}" ]; then train_method "$m"; fi
  evaluate_method "$m"
done

# ---- tables ------------------------------------------------------------------------------------

# metric METHOD SCENARIO KEY FORMAT: a value of OUT/METHOD/scenarios.json, formatted; "–" if absent.
metric() {
  local f=$out/$1/scenarios.json
  [ -f "$f" ] || { echo "–"; return; }
  awk -v scen="$2" -v key="$3" -v fmt="$4" '
    index($0, "\"scenario\": \"" scen "\"") {
      if (match($0, "\"" key "\": [^,}]*")) {
        v = substr($0, RSTART + length(key) + 4, RLENGTH - length(key) - 4)
        if (v == "null") print "–"; else if (fmt == "%") printf "%.1f\n", 100 * v; else printf fmt "\n", v
        found = 1
      }
    }
    END { if (!found) print "–" }' "$f"
}
have() { [ -f "$out/$1/scenarios.json" ]; }
label_of() {
  case $1 in
    drqn) echo "curricular DRQN" ;; dqn3) echo "curricular 3-frame DQN" ;; ppo3) echo "3-frame PPO" ;;
    drqn-no-lstm) echo "DRQN − LSTM (1-frame DQN)" ;; drqn-no-curriculum) echo "DRQN − curriculum" ;;
    drqn-2d) echo "2D-input DRQN (0.55–0.65 m slice)" ;; drqn-r2d2) echo "DRQN, stored state + burn-in" ;;
    dwa) echo "DWA on the local costmap" ;; greedy) echo "straight to the goal (blind)" ;;
  esac
}
# The paper's numbers (its Gazebo world; DESIGN.md): SR random, ER, RT, AAVC, SR office, SR coffee.
paper_of() {
  case $1 in
    drqn) echo "92 715 6.78 0.43 88.5 81.5" ;; dqn3) echo "76.5 445 7.94 0.56 38.5 61.5" ;;
    ppo3) echo "57.5 404 5.88 0.49 56.0 60.3" ;; drqn-no-lstm) echo "72.5 482 7.68 0.38 – –" ;;
    drqn-no-curriculum) echo "86.5 610 7.84 0.53 – –" ;; *) echo "– – – – – –" ;;
  esac
}
random_row() {  # | method | SR | ER | RT | AAVC | paper SR | ER | RT | AAVC |
  local p; read -r -a p <<< "$(paper_of "$1")"
  echo "| $(label_of "$1") | $(metric "$1" random success_rate %) | $(metric "$1" random expected_return %.0f) |" \
       "$(metric "$1" random reach_time %.2f) | $(metric "$1" random aavc %.2f) | ${p[0]} | ${p[1]} | ${p[2]} | ${p[3]} |"
}
scenario_row() {  # | method | SR random | office | coffee | paper random | office | coffee |
  local p; read -r -a p <<< "$(paper_of "$1")"
  echo "| $(label_of "$1") | $(metric "$1" random success_rate %) | $(metric "$1" office success_rate %) |" \
       "$(metric "$1" coffee success_rate %) | ${p[0]} | ${p[4]} | ${p[5]} |"
}
training_row() {
  local dir=$out/$1 steps_done=– wall=– episodes_done=– best=– model=${use[$1]:-}
  if [ -n "$model" ]; then
    echo "| $(label_of "$1") | evaluated from $model | | | |"
    return
  fi
  [ -f "$dir/log.csv" ] || return 0
  steps_done=$(env_steps_of "$dir")
  episodes_done=$(awk 'NR > 1 && NF { n++ } END { print n + 0 }' "$dir/log.csv")
  # wall time of all the run's sessions, a hex float in trainer_state.yaml (bash's printf reads it)
  wall=$(awk '$1 == "wall_s:" { print $2; exit }' "$dir/trainer_state.yaml" 2> /dev/null)
  wall=$(printf '%.0f' "${wall:-0}" 2> /dev/null || echo –)
  [ -f "$dir/eval.csv" ] && best=$(awk -F, 'NR > 1 && $5 > b { b = $5 } END { printf "%.1f\n", 100 * b }' "$dir/eval.csv")
  echo "| $(label_of "$1") | $steps_done | $episodes_done | $wall | $best |"
}

{
  echo "# Comparison of the methods"
  echo
  echo "Generated by \`tools/compare.sh\` ($(date -u +%Y-%m-%d), $episodes episodes per scenario, seeds 0…$((episodes - 1)))."
  echo "Success rates (SR) in %, ER expected return, RT reach time (s) of the successful episodes,"
  echo "AAVC average angular velocity change (rad/s). The paper's numbers come from its own Gazebo world:"
  echo "a reference, not a target to copy."
  [ -z "$steps" ] || { echo; echo "**Tiny budget ($steps environment steps per method): a test of the pipeline, not results.**"; }
  echo
  echo "## Table 2: DRL methods on the random scenarios"
  echo
  echo "| method | SR | ER | RT | AAVC | paper SR | paper ER | paper RT | paper AAVC |"
  echo "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"
  for m in drqn dqn3 ppo3; do have $m && random_row $m; done
  echo
  echo "## Table 3: success rate on the three scenario families"
  echo
  echo "| method | random | office-like | coffee-like | paper random | paper office | paper coffee |"
  echo "| --- | --- | --- | --- | --- | --- | --- |"
  for m in drqn dqn3 ppo3 drqn-2d dwa; do have $m && scenario_row $m; done
  echo
  echo "## Table 4: ablations on the random scenarios"
  echo
  echo "| method | SR | ER | RT | AAVC | paper SR | paper ER | paper RT | paper AAVC |"
  echo "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"
  for m in drqn drqn-no-lstm drqn-no-curriculum; do have $m && random_row $m; done
  echo
  echo "## Beyond the paper: 2D input, recurrent replay, a classical planner"
  echo
  echo "| method | SR random | SR office | SR coffee | ER random | RT random | AAVC random |"
  echo "| --- | --- | --- | --- | --- | --- | --- |"
  for m in drqn drqn-2d drqn-r2d2 dwa greedy; do
    have $m || continue
    echo "| $(label_of $m) | $(metric $m random success_rate %) | $(metric $m office success_rate %) |" \
         "$(metric $m coffee success_rate %) | $(metric $m random expected_return %.0f) |" \
         "$(metric $m random reach_time %.2f) | $(metric $m random aavc %.2f) |"
  done
  echo
  echo "## Training"
  echo
  echo "| method | environment steps | episodes | wall time (s) | best held-out SR |"
  echo "| --- | --- | --- | --- | --- |"
  for m in drqn dqn3 ppo3 drqn-no-lstm drqn-no-curriculum drqn-2d drqn-r2d2; do training_row $m; done
  echo
  echo "Curves: \`fig4_methods.png\` (DRQN, 3-frame DQN, PPO), \`fig4_ablations.png\` (DRQN and its"
  echo "ablations), \`fig_variants.png\` (DRQN, 2D input, stored state)."
} > "$out/comparison.md.tmp"
mv "$out/comparison.md.tmp" "$out/comparison.md"

# ---- curves ------------------------------------------------------------------------------------

plot() {  # plot OUT_PNG METHOD...: the methods that have a training log
  local png=$1 runs=() labels=()
  shift
  for m in "$@"; do
    [ -f "$out/$m/log.csv" ] || continue
    runs+=("$out/$m")
    labels+=("$m")
  done
  [ ${#runs[@]} -gt 0 ] || return 0
  "$build/tools/drqn-plot" "${runs[@]}" --labels "$(IFS=,; echo "${labels[*]}")" --out "$out/$png" ||
    die "drqn-plot failed for $png"
}
plot fig4_methods.png drqn dqn3 ppo3
plot fig4_ablations.png drqn drqn-no-lstm drqn-no-curriculum
plot fig_variants.png drqn drqn-2d drqn-r2d2
echo "compare.sh: $out/comparison.md" >&2
