#!/usr/bin/env bash
# Runs the drivers on bad and odd inputs and writes docs/reliability.md's table: for each case
# the exit code, the outcome (clear error / warning / handled / crash) and the first line the
# tool printed, and for every case that names an input as an output whether the input survived.
#
#   bash tools/reliability.sh [--build DIR] [--out FILE]    (default build/, docs/reliability.md)
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=$root/build
out=$root/docs/reliability.md
while [ $# -gt 0 ]; do
  case $1 in
    --build) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    -h|--help) sed -n '2,6p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "reliability.sh: unknown option '$1' (try --help)" >&2; exit 2 ;;
  esac
done
bin=$build/tools
for t in drqn-filter drqn-costmap drqn-sim drqn-eval drqn-train drqn-plot drqn-run drqn-make-sample; do
  [ -x "$bin/$t" ] || { echo "reliability.sh: $bin/$t not built (bash tools/setup.sh --no-run)" >&2; exit 1; }
done

w=$(mktemp -d /tmp/drqn-reliability.XXXXXX)
trap 'rm -rf "$w"' EXIT
model=$root/data/models/drqn.bin
tiny=$root/data/configs/tiny.yaml
cp "$model" "$w/model.bin"
"$bin/drqn-sim" cloud --random 1 --out "$w/cloud.pcd" > /dev/null
"$bin/drqn-sim" scenario --random 1 --out "$w/scenario.yaml" > /dev/null
"$bin/drqn-sim" record --random 3 --greedy --max-steps 4 --out "$w/rec" > /dev/null
mkdir -p "$w/run" && printf 'env_steps,episode\n1,1\n' > "$w/run/log.csv"
cp "$tiny" "$w/run/model.bin"
ln -s "$w/cloud.pcd" "$w/link.png"
printf 'this is not a point cloud\n\001\002' > "$w/garbage.pcd"
head -c 300 "$w/cloud.pcd" > "$w/truncated.pcd"
printf 'VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1\nDATA ascii\n1 two 3\n' > "$w/words.pcd"
printf 'format: drqn-scenario/1\narena: {size: [6, 6]}\nstart: {x: -2, y: 0}\ngoal: {x: 2, y: 0}\ngoal: {x: 1, y: 0}\n' > "$w/dup.yaml"
printf 'format: drqn-scenario/1\narena: {size: [6, 6]}\nstart: {x: -2, y: 0}\ngoal: {x: 2, y: 0}\nobstacles:\n  - {type: box, center: [0, 0], size: [0.2, 6], height: 1}\n' > "$w/walled.yaml"
printf 'format: drqn-scenario/1\narena: {size: [6, 6]}\nstart: {x: -2, y: 0}\ngoal: {x: 2, y: 0}\nobstacles:\n  - {type: cylinder, center: [1, 1], radius: 0.2, height: 1, motion: {speed: 1e30, waypoints: [[1, 2]]}}\n' > "$w/fast.yaml"
printf 'format: drqn-scenario/1\narena: {size: [6, 6]}\nstart: {x: -2, y: 0}\ngoal: {x: 2, y: 0}\nobstacles:\n  - {type: cylinder, center: [1, 1], radius: 0.2, height: 1, motion: {speed: 0.5, waypoints: [[9, 0]]}}\n' > "$w/outside.yaml"
printf 'camera:\n  mount: {z: -0.5}\n' > "$w/below.yaml"
printf 'camera:\n  mount: {pitch: 1e6}\n' > "$w/pitch.yaml"
printf 'inherit: %s\nseed: 3\nseed: 4\n' "$tiny" > "$w/dupconfig.yaml"
printf 'inherit: %s\nagent: {batch_size: [1, 2}\n' "$tiny" > "$w/syntax.yaml"
head -c 100 "$model" > "$w/cut.bin"

rows=()
counts_error=0 counts_warning=0 counts_handled=0 counts_crash=0 kept=0 lost=0
# case TOOL "what" ARGS... ; a leading KEEP=FILE checks that FILE is byte for byte unchanged.
case_() {
  local keep=""
  if [[ $1 == KEEP=* ]]; then keep=${1#KEEP=}; shift; fi
  local tool=$1 what=$2; shift 2
  local sum_before=""
  [ -n "$keep" ] && sum_before=$(sha256sum "$keep" | cut -d' ' -f1)
  local code=0
  (cd "$w" && "$bin/$tool" "$@" > "$w/stdout" 2> "$w/stderr") || code=$?
  local first
  first=$(grep -v -e '^Run with --help' -e '^$' "$w/stderr" | head -1 | sed "s|$w|W|g; s/|/\\\\|/g" | cut -c1-150)
  local outcome
  if [ $code -ge 128 ]; then outcome=crash; counts_crash=$((counts_crash + 1))
  elif [ $code -ne 0 ]; then outcome="clear error"; counts_error=$((counts_error + 1))
  elif grep -q 'warning' "$w/stderr"; then outcome=warning; counts_warning=$((counts_warning + 1))
  else outcome=handled; counts_handled=$((counts_handled + 1)); first=${first:-"(exit 0)"}; fi
  local input=""
  if [ -n "$keep" ]; then
    if [ "$(sha256sum "$keep" | cut -d' ' -f1)" = "$sum_before" ]; then input="kept"; kept=$((kept + 1))
    else input="**overwritten**"; lost=$((lost + 1)); fi
  fi
  rows+=("| $tool | $what | $code | $outcome | $input | \`$first\` |")
}

case_ drqn-filter "missing input" "$w/none.pcd" "$w/o.pcd"
case_ drqn-filter "a folder as input" "$w" "$w/o.pcd"
case_ drqn-filter "garbage PCD" "$w/garbage.pcd" "$w/o.pcd"
case_ drqn-filter "truncated PCD" "$w/truncated.pcd" "$w/o.pcd"
case_ drqn-filter "ASCII PCD with a word" "$w/words.pcd" "$w/o.pcd"
case_ KEEP="$w/cloud.pcd" drqn-filter "OUT = IN" "$w/cloud.pcd" "$w/cloud.pcd"
case_ drqn-filter "OUT in a missing folder" "$w/cloud.pcd" "$w/no/o.pcd"
case_ drqn-filter "--leaf 0" "$w/cloud.pcd" "$w/o.pcd" --leaf 0
case_ drqn-filter "--repeat 0" "$w/cloud.pcd" "$w/o.pcd" --repeat 0
case_ KEEP="$w/cloud.pcd" drqn-costmap "OUT = IN" "$w/cloud.pcd" "$w/cloud.pcd"
case_ KEEP="$w/cloud.pcd" drqn-costmap "OUT a symlink to IN" "$w/cloud.pcd" "$w/link.png"
case_ drqn-costmap "--scale 100" "$w/cloud.pcd" "$w/o.png" --color --scale 100
case_ drqn-costmap "--pose with two numbers" "$w/cloud.pcd" "$w/o.png" --pose 1,2
case_ drqn-costmap "camera below the floor" "$w/cloud.pcd" "$w/o.png" --config "$w/below.yaml"
case_ KEEP="$w/scenario.yaml" drqn-sim "depth --out = --scenario" depth --scenario "$w/scenario.yaml" --out "$w/scenario.yaml"
case_ drqn-sim "--random -1" depth --random -1 --out "$w/o.png"
case_ drqn-sim "--level 99" depth --random 1 --level 99 --out "$w/o.png"
case_ drqn-sim "a key written twice" depth --scenario "$w/dup.yaml" --out "$w/o.png"
case_ drqn-sim "obstacle at 1e30 m/s" depth --scenario "$w/fast.yaml" --out "$w/o.png"
case_ drqn-sim "waypoint outside the arena" depth --scenario "$w/outside.yaml" --out "$w/o.png"
case_ drqn-sim "pitch 1e6 deg" depth --random 1 --config "$w/pitch.yaml" --out "$w/o.png"
case_ drqn-sim "action 99" rollout --random 1 --actions 1,99 --out "$w/roll"
case_ KEEP="$w/model.bin" drqn-eval "--json = --model" --model "$w/model.bin" --scenario office --episodes 1 --json "$w/model.bin"
case_ KEEP="$w/scenario.yaml" drqn-eval "--failures = --scenario" --model "$model" --scenario "$w/scenario.yaml" --episodes 1 --failures "$w/scenario.yaml"
case_ drqn-eval "--json /proc/x (checked first)" --model "$model" --scenario all --json /proc/x.json
case_ drqn-eval "--json a folder" --model "$model" --scenario office --episodes 1 --json "$w"
case_ drqn-eval "--seed -1" --model "$model" --seed -1
case_ drqn-eval "--episodes 0" --model "$model" --episodes 0
case_ drqn-eval "--level 99" --model "$model" --scenario random --episodes 1 --level 99
case_ drqn-eval "a folder as the model" --model "$w" --scenario office --episodes 1
case_ drqn-eval "a cut model file" --model "$w/cut.bin" --scenario office --episodes 1
case_ drqn-eval "an unreachable goal" --model "$model" --scenario "$w/walled.yaml" --episodes 1 --quiet
case_ drqn-eval "an unreachable goal, --strict" --model "$model" --scenario "$w/walled.yaml" --episodes 1 --strict
case_ drqn-eval "--controller hybird" --model "$model" --scenario office --episodes 1 --controller hybird
case_ drqn-eval "--set planner.inflatoin=0.3" --model "$model" --scenario office --episodes 1 --controller hybrid --set planner.inflatoin=0.3
case_ KEEP="$w/run/model.bin" drqn-train "--config DIR/model.bin --out DIR" --config "$w/run/model.bin" --out "$w/run" --quiet
case_ drqn-train "a bad --init (no folder left)" --config "$tiny" --init "$w/run/log.csv" --out "$w/newrun" --quiet
case_ drqn-train "a key written twice" --config "$w/dupconfig.yaml" --out "$w/t2" --quiet
case_ drqn-train "a folder as --config" --config "$w" --out "$w/t6" --quiet
case_ drqn-sim "a folder as --config" depth --random 1 --config "$w" --out "$w/o.png"
case_ drqn-costmap "a folder as --config" "$w/cloud.pcd" "$w/o.png" --config "$w"
case_ drqn-eval "a folder as --dwa-config" --model "$model" --policy dwa --dwa-config "$w" --scenario office --episodes 1
case_ drqn-train "a YAML syntax error" --config "$w/syntax.yaml" --out "$w/t3" --quiet
case_ drqn-train "--max-wall-s -3" --config "$tiny" --out "$w/t4" --max-wall-s -3
case_ drqn-train "--seed -1" --config "$tiny" --out "$w/t5" --seed -1
case_ KEEP="$w/run/log.csv" drqn-plot "--out RUN/log.csv" "$w/run" --out "$w/run/log.csv"
case_ drqn-plot "a missing run" "$w/none" --out "$w/p.png"
case_ KEEP="$w/rec/poses.csv" drqn-run "--out = --recording, --overwrite" --model "$model" --recording "$w/rec" --out "$w/rec" --overwrite
case_ KEEP="$w/rec/frames/000000.pcd" drqn-run "--out inside the recording, --overwrite" --model "$model" --recording "$w/rec" --out "$w/rec/frames" --overwrite
case_ drqn-run "a missing recording" --model "$model" --recording "$w/none" --out "$w/r2"
case_ drqn-make-sample "--seed -1" --seed -1 --out "$w/s.pcd"
[ -e "$w/newrun" ] && rows+=("| drqn-train | (the bad --init run left a folder) | | **folder left** | | |")

{
  echo "# Reliability: what the tools do with bad and odd input"
  echo
  echo "Generated by \`bash tools/reliability.sh\` ($(date -u +%Y-%m-%d), $(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)); do not edit by hand."
  echo "Each row runs one driver on one input in a scratch folder (W). *clear error*: a non-zero"
  echo "exit with the one line shown; *warning*: exit 0 with a warning; *handled*: exit 0;"
  echo "*crash*: killed by a signal. *input*: for a case that names an input as an output, whether"
  echo "the input is byte for byte unchanged."
  echo
  echo "${#rows[@]} cases: $counts_error clear errors, $counts_warning warnings, $counts_handled handled, $counts_crash crashes;"
  echo "inputs named as outputs: $kept kept, $lost overwritten."
  echo
  echo "| tool | input | exit | outcome | input | first line |"
  echo "| --- | --- | --- | --- | --- | --- |"
  printf '%s\n' "${rows[@]}"
  echo
  echo "## The Navigator under faults"
  echo
  echo "\`tests/nav/test_navigator_faults.cpp\` (ctest \`NavigatorFaults.*\`) replays a recorded episode with"
  echo "faults injected, each alone and in 12 seeded random combinations; the outcome of each:"
  echo
  echo "| fault | status of the faulty frame | command | after the fault |"
  echo "| --- | --- | --- | --- |"
  echo "| dropped frames | \`ok\` (\`dropped_frames\` counted; a gap > \`limits.max_frame_gap\` restarts the history) | the policy's | ok |"
  echo "| duplicated stamp | \`time_went_backwards\` | stop | ok on the next frame |"
  echo "| out-of-order stamp | \`time_went_backwards\` | stop | ok on the next frame |"
  echo "| empty cloud | \`ok\` (the map rolls, memory kept) | the policy's | ok |"
  echo "| all-NaN cloud | \`ok\`, the message says for how long no valid point came | the policy's, on the memory | ok |"
  echo "| odometry jump of 1 m | \`pose_jump\` (map and history cleared) | stop | ok on the next frame |"
  echo "| odometry jump of 90° | \`pose_jump\` | stop | ok on the next frame |"
  echo "| stalled odometry (0.6 s) | \`stale_odometry\` | stop | ok when odometry resumes |"
  echo "| NaN odometry | \`invalid_input\` (names the field) | stop | ok on the next frame |"
  echo "| clock set back 100 s | \`time_went_backwards\` (starts over on the new clock) | stop | ok on the next frame |"
  echo "| goal changed mid-run | \`ok\` | the policy's, toward the new goal | ok |"
  echo "| 2M-point cloud | \`ok\` | the policy's | ok (time: [benchmarks.md](benchmarks.md)) |"
  echo
  echo "The ROS node stops a moving robot once when no cloud came for \`~stale_after\` (0.5 s), status"
  echo "\`no_cloud\` (\`NodeTest.NoCloudForStaleAfterStopsTheRobot\`, on a real roscore)."
  echo
  echo "## Fuzzing"
  echo
  echo "Bounded, seeded fuzz runs of the readers (tests/nav/test_recording_fuzz.cpp: byte flips,"
  echo "insertions, deletions, truncations, duplicated lines, odd number tokens; each reader returns a"
  echo "well-formed result or throws its error naming the file, at most 4 000 cases or 3 s each) are"
  echo "unit tests: CI runs them in the release build and under ASan+UBSan (\`bash tools/test.sh"
  echo "--sanitize\`). The cases of this build's run:"
  echo
  fuzz=$build/tests/nav/test_recording_fuzz
  if [ -x "$fuzz" ]; then
    echo "| reader | cases, seed, outcome |"
    echo "| --- | --- |"
    "$fuzz" 2>/dev/null | grep ' cases (seed ' | sed 's/^\([^:]*\): \(.*\)$/| \1 | \2 |/'
  else
    echo "(not built: $fuzz)"
  fi
} > "$out.tmp"
mv "$out.tmp" "$out"
echo "$out: ${#rows[@]} cases, $counts_error clear errors, $counts_warning warnings, $counts_handled handled, $counts_crash crashes, $lost inputs overwritten"
