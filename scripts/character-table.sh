#!/usr/bin/env bash
# The walk of every humanoid character in ../shared/motion-data and of the default character, each
# with its own database and policy made with the defaults (`stride motion build`, `stride train`)
# and nothing set per character by hand, through `stride experiment` (fuzzy + RL and pure RL on the
# same layouts). Prints one Markdown table (docs/walk.md quotes it).
#
#   scripts/character-table.sh [--runs N] [--seed S] [--foot-lock on|off] [--no-synthesis]
#
# Defaults: 30 layouts per density from --seed 1, the development range (docs/walk.md, "Which
# layouts each figure was tuned on"); pass --seed 500000 for the report range.
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$HOME/.cargo/bin:$PATH"

runs=30 seed=1 lock=on build_flags=()
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) runs=$2; shift 2 ;;
    --seed) seed=$2; shift 2 ;;
    --foot-lock) lock=$2; shift 2 ;;
    --no-synthesis) build_flags+=(--no-synthesis); shift ;;
    *) echo "usage: scripts/character-table.sh [--runs N] [--seed S] [--foot-lock on|off] [--no-synthesis]" >&2; exit 2 ;;
  esac
done

shared=../shared/motion-data
[ -d "$shared" ] || { echo "character-table: ../shared/motion-data is absent" >&2; exit 1; }
cargo build --release --quiet --manifest-path rust-core/Cargo.toml -p stride-cli
stride=rust-core/target/release/stride
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

characters=(
  "default|public/models/character.glb"
  "KayKit MovementBasic|$shared/kaykit-character-animations-cc0/Rig_Medium_MovementBasic.glb"
  "KayKit MovementAdvanced|$shared/kaykit-character-animations-cc0/Rig_Medium_MovementAdvanced.glb"
  "RobotExpressive|$shared/threejs-robotexpressive/RobotExpressive.glb"
  "CesiumMan|$shared/khronos-cesiumman/CesiumMan.glb"
  "Quaternius cyberpunk|$shared/quaternius-cyberpunk-cc0/Character.glb"
  "KayKit MovementBasic + MovementAdvanced (one set)|$shared/kaykit-character-animations-cc0/Rig_Medium_MovementBasic.glb $shared/kaykit-character-animations-cc0/Rig_Medium_MovementAdvanced.glb"
  "CMU 131 (BVH set: 131_01 + 131_02)|$shared/cmu-mocap-131-start-walk-stop"
)

echo "| character | intervals (synthesized) | fuzzy + RL reached: sparse / semi / cluttered | path-length ratio | foot-skate mm/frame | pure RL reached |"
# (path-length ratio and foot-skate over the layouts fuzzy + RL reached)
echo "|---|---|---|---|---|---|"
for entry in "${characters[@]}"; do
  name=${entry%%|*} tag=$(echo "$name" | tr -c 'A-Za-z0-9' _)
  # One file, a folder, or several files of one skeleton (space-separated; no spaces in paths).
  read -r -a source <<< "${entry#*|}"
  source_flags=()
  for f in "${source[@]}"; do source_flags+=(--source "$f"); done
  db=$work/$tag-db.json policy=$work/$tag-policy.json out=$work/$tag-exp
  if ! "$stride" motion build "${source[@]}" "${build_flags[@]}" -o "$db" > "$work/$tag.log" 2>&1; then
    echo "| $name | no database: $(tail -1 "$work/$tag.log") | | | | |"
    continue
  fi
  "$stride" train "$db" -o "$policy" >> "$work/$tag.log" 2>&1
  "$stride" experiment --runs "$runs" --seed "$seed" --config fuzzy-rl,pure-rl --foot-lock "$lock" \
    --db "$db" "${source_flags[@]}" --policy "$policy" -o "$out" >> "$work/$tag.log" 2>&1
  node -e '
    const [dbPath, resultsPath, name] = process.argv.slice(1);
    const db = JSON.parse(require("fs").readFileSync(dbPath, "utf8"));
    const r = JSON.parse(require("fs").readFileSync(resultsPath, "utf8"));
    const made = new Set(db.clips.map((c, i) => (c.synthesized ? i : -1)).filter((i) => i >= 0));
    const synth = db.intervals.filter((i) => made.has(i.clip)).length;
    const order = ["sparse", "semi-cluttered", "cluttered"];
    const pct = (e) => (e ? `${(100 * e.success_rate).toFixed(0)}%` : "-");
    const num = (v, d) => (typeof v === "number" && Number.isFinite(v) ? v.toFixed(d) : "-");
    const f = order.map((d) => r.scenarios[d]?.["fuzzy-rl"]);
    const p = order.map((d) => r.scenarios[d]?.["pure-rl"]);
    console.log(`| ${name} | ${db.intervals.length} (${synth}) | ${f.map(pct).join(" / ")} | ${f.map((e) => num(e?.own_successes?.path_length_ratio, 2)).join(" / ")} | ${f.map((e) => num(e?.own_successes?.foot_skate_mm_per_frame, 2)).join(" / ")} | ${p.map(pct).join(" / ")} |`);
  ' "$db" "$out/results.json" "$name"
done
echo
echo "(\`scripts/character-table.sh --runs $runs --seed $seed --foot-lock $lock ${build_flags[*]}\`, $(date -u +%F))"
