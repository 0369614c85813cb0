#!/usr/bin/env bash
# Regenerates the current-results tables of docs/results.md: evaluates the shipped models and the
# straight-to-goal policy with the controller presets on seeds 0-199 of each family and on every
# held-out layout of data/scenarios/heldout/ (the report set), keeps each run's JSON under
# docs/results/, and writes the tables between the `<!-- current-table -->` and
# `<!-- heldout-table -->` markers, with 95 % Wilson intervals beside each success rate.
#
#   bash tools/results-table.sh                  evaluate (a few minutes per row) and write the table
#   bash tools/results-table.sh --render-only    rewrite the table from the JSON already in docs/results/
#
# Options: --build DIR (default build/), --episodes N (default 200; the table says how many),
# --heldout-episodes N (per held-out layout, default 50).
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=$root/build
episodes=200
heldout_episodes=50
render_only=0
while (($#)); do
  case $1 in
    --build) build=${2:?--build needs a directory}; shift ;;
    --episodes) episodes=${2:?--episodes needs a number}; shift ;;
    --heldout-episodes) heldout_episodes=${2:?--heldout-episodes needs a number}; shift ;;
    --render-only) render_only=1 ;;
    -h|--help) sed -n '2,10p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "results-table.sh: unknown option '$1' (try --help)" >&2; exit 2 ;;
  esac
  shift
done

out=$root/docs/results
doc=$root/docs/results.md
for mark in current-table heldout-table; do
  grep -q "^<!-- $mark -->\$" "$doc" && grep -q "^<!-- /$mark -->\$" "$doc" ||
    { echo "results-table.sh: $doc lacks the <!-- $mark --> markers" >&2; exit 1; }
done
mapfile -t layouts < <(ls "$root"/data/scenarios/heldout/*.yaml)
# name | column header | drqn-eval arguments (the held-out table's methods)
heldout_rows=(
  "heldout-drqn-none|DRQN alone (\`drqn.bin\`, none)|--model data/models/drqn.bin --controller none"
  "heldout-greedy-hybrid|classical stack (\`--policy greedy --controller hybrid\`)|--policy greedy --controller hybrid"
  "heldout-drqn-2h-hybrid|DRQN in the stack (\`drqn-2h.bin\`, hybrid)|--model data/models/drqn-2h.bin --controller hybrid"
  "heldout-oracle-none|oracle on the ground truth (\`--policy oracle\`)|--policy oracle --controller none"
)

# name | what the row is | drqn-eval arguments
rows=(
  "drqn-none|DRQN alone (\`drqn.bin\`, \`--controller none\`, the main job)|--model data/models/drqn.bin --controller none"
  "drqn-2h-hybrid|DRQN in the hybrid stack (\`drqn-2h.bin\`, \`--controller hybrid\`, the hybrid preset)|--model data/models/drqn-2h.bin --controller hybrid"
  "drqn-hybrid|DRQN in the hybrid stack (\`drqn.bin\`, \`--controller hybrid\`)|--model data/models/drqn.bin --controller hybrid"
  "greedy-hybrid|straight-to-goal in the hybrid stack (\`--policy greedy --controller hybrid\`)|--policy greedy --controller hybrid"
  "greedy-none|straight-to-goal alone (\`--policy greedy --controller none\`)|--policy greedy --controller none"
  "oracle-none|the oracle teacher alone, on the simulator's ground truth (\`--policy oracle --controller none\`)|--policy oracle --controller none"
)

if ((!render_only)); then
  [ -x "$build/tools/drqn-eval" ] || { echo "results-table.sh: no $build/tools/drqn-eval (build first)" >&2; exit 1; }
  mkdir -p "$out"
  for row in "${rows[@]}"; do
    IFS='|' read -r name _ args <<<"$row"
    echo "results-table.sh: $name: drqn-eval $args --scenario all --episodes $episodes" >&2
    # shellcheck disable=SC2086
    (cd "$root" && "$build/tools/drqn-eval" $args --scenario all --episodes "$episodes" --quiet \
      --json "$out/$name.json.tmp" > /dev/null)
    mv "$out/$name.json.tmp" "$out/$name.json"
  done
  for row in "${heldout_rows[@]}"; do
    IFS='|' read -r name _ args <<<"$row"
    echo "results-table.sh: $name: drqn-eval $args on ${#layouts[@]} held-out layouts, $heldout_episodes episodes each" >&2
    # shellcheck disable=SC2086
    (cd "$root" && "$build/tools/drqn-eval" $args --scenario "${layouts[@]}" --episodes "$heldout_episodes" --quiet \
      --json "$out/$name.json.tmp" > /dev/null)
    mv "$out/$name.json.tmp" "$out/$name.json"
  done
fi

# One table row from a drqn-eval JSON: SR [Wilson 95 %] per family, collisions, timeouts.
render_row() {
  awk -v label="$2" '
    function field(line, key,   m) {
      if (match(line, "\"" key "\": *[^,}]+")) { m = substr(line, RSTART, RLENGTH); sub(/^[^:]*: */, "", m); gsub(/"/, "", m); return m }
      return ""
    }
    function wilson(p, n,   z, d, c, h) {
      z = 1.959964; d = 1 + z * z / n; c = (p + z * z / (2 * n)) / d
      h = z * sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
      return sprintf("%.1f [%.1f, %.1f]", 100 * p, 100 * (c - h), 100 * (c + h))
    }
    /"scenario"/ {
      s = field($0, "scenario"); n = field($0, "episodes") + 0
      sr[s] = wilson(field($0, "success_rate") + 0, n)
      ct[s] = sprintf("%.1f / %.1f", 100 * field($0, "collision_rate"), 100 * field($0, "timeout_rate"))
      eps = n
    }
    END {
      printf "| %s | %s | %s | %s | %s | %s | %s |\n", label, sr["random"], ct["random"], sr["office"], ct["office"], sr["coffee"], ct["coffee"]
    }' "$1"
}

table=$(mktemp)
trap 'rm -f "$table"' EXIT
{
  echo "| method | SR random % [95 % CI] | coll. / timeout % | SR office-like % | coll. / timeout % | SR coffee-like % | coll. / timeout % |"
  echo "| --- | --- | --- | --- | --- | --- | --- |"
  for row in "${rows[@]}"; do
    IFS='|' read -r name label _ <<<"$row"
    [ -f "$out/$name.json" ] || { echo "results-table.sh: no $out/$name.json (run without --render-only)" >&2; exit 1; }
    render_row "$out/$name.json" "$label"
  done
  n=$(grep -o '"episodes": *[0-9]*' "$out/${rows[0]%%|*}.json" | head -n 1 | grep -o '[0-9]*$')
  echo
  echo "Seeds 0–$((n - 1)) of each family (the report set), the default sensing (docs/design.md); JSON in"
  echo "docs/results/, regenerated by \`bash tools/results-table.sh\`."
} > "$table"
# The held-out table: one row per layout, one column per method, and the pooled row.
heldout=$(mktemp)
{
  header="| layout"
  sep="| ---"
  for row in "${heldout_rows[@]}"; do
    IFS='|' read -r _ label _ <<<"$row"
    header+=" | $label"
    sep+=" | ---"
  done
  echo "$header |"
  echo "$sep |"
  files=()
  for row in "${heldout_rows[@]}"; do
    IFS='|' read -r name _ _ <<<"$row"
    [ -f "$out/$name.json" ] || { echo "results-table.sh: no $out/$name.json (run without --render-only)" >&2; exit 1; }
    files+=("$out/$name.json")
  done
  awk '
    function field(line, key,   m) {
      if (match(line, "\"" key "\": *[^,}]+")) { m = substr(line, RSTART, RLENGTH); sub(/^[^:]*: */, "", m); gsub(/"/, "", m); return m }
      return ""
    }
    function wilson(k, n,   p, z, d, c, h) {
      p = k / n; z = 1.959964; d = 1 + z * z / n; c = (p + z * z / (2 * n)) / d
      h = z * sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
      return sprintf("%.1f [%.1f, %.1f]", 100 * p, 100 * (c - h), 100 * (c + h))
    }
    FNR == 1 { f++ }
    /"scenario"/ {
      s = field($0, "scenario"); n = field($0, "episodes") + 0; k = field($0, "success_rate") * n
      if (f == 1) order[++count] = s
      succ[f, s] = k; eps[f, s] = n; tk[f] += k; tn[f] += n
    }
    END {
      for (i = 1; i <= count; ++i) {
        line = "| " order[i]
        for (j = 1; j <= f; ++j) line = line " | " wilson(succ[j, order[i]], eps[j, order[i]])
        print line " |"
      }
      line = "| **all " count " layouts**"
      for (j = 1; j <= f; ++j) line = line " | **" wilson(tk[j], tn[j]) "**"
      print line " |"
    }' "${files[@]}"
  echo
  n=$(grep -o '"episodes": *[0-9]*' "${files[0]}" | head -n 1 | grep -o '[0-9]*$')
  echo "SR % [95 % Wilson interval] per layout over seeds 0–$((n - 1)), which vary the sensor noise. Regenerated by"
  echo "\`bash tools/results-table.sh\`."
} > "$heldout"

# Writes file $3 between the markers <!-- $2 --> and <!-- /$2 --> of $1.
fill() {
  awk -v table="$3" -v mark="$2" '
    $0 == "<!-- " mark " -->" { print; while ((getline line < table) > 0) print line; skip = 1; next }
    $0 == "<!-- /" mark " -->" { skip = 0 }
    !skip { print }' "$1" > "$1.tmp" && mv "$1.tmp" "$1"
}
fill "$doc" current-table "$table"
fill "$doc" heldout-table "$heldout"
rm -f "$heldout"
echo "results-table.sh: wrote the current tables into $doc" >&2
