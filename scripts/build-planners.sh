#!/usr/bin/env bash
# Makes the pure-RL baseline planners the page loads, one per density, into public/planners/
# (`pure-rl-DENSITY.json` and its learning curve `pure-rl-DENSITY.curve.csv`). They are generated,
# not kept in git: `npm start`, `npm run build` and `npm test` call this script first.
#
# Each planner is `stride train-pure-rl public/motion/default-db.json --density D --seed 1
# --episodes 5000` (docs/pure-rl.md): the same database and options give the same bytes, and the
# page's Web Worker trains the same file when one is missing. A density is trained again only when
# its outputs are older than one of their inputs: the release `stride` binary (cargo rebuilds it
# when the core changes) and the motion database. The fuzzy engine is not an input: the pure-RL
# baseline does not use it.
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$HOME/.cargo/bin:$PATH"

say() { printf 'build-planners: %s\n' "$*" >&2; }

db=public/motion/default-db.json
out=public/planners
stride=rust-core/target/release/stride
[ -f "$db" ] || { say "$db is absent (it is committed: is this a checkout of the project?)"; exit 1; }

# From rust-core/ so that its .cargo/config.toml applies; a no-op when the binary is up to date.
(cd rust-core && cargo build --release --quiet -p stride-cli)

# True when every output exists and is newer than every input.
up_to_date() {
  local output input
  for output in "$@"; do
    [ -f "$output" ] || return 1
    for input in "$stride" "$db"; do
      [ "$output" -nt "$input" ] || return 1
    done
  done
}

mkdir -p "$out"
# Trained into a scratch directory and moved into place at the end, so that an interrupted run
# never leaves a partial file newer than its inputs.
scratch=$(mktemp -d rust-core/target/planners.XXXXXX)
trap 'rm -rf "$scratch"' EXIT
for density in sparse semi-cluttered cluttered; do
  planner=$out/pure-rl-$density.json
  curve=$out/pure-rl-$density.curve.csv
  if up_to_date "$planner" "$curve"; then
    say "$planner is up to date"
    continue
  fi
  # --eval-runs 0: the held-out evaluation is for people reading the figures, not for the file.
  "$stride" train-pure-rl "$db" --density "$density" -o "$scratch/pure-rl-$density.json" \
    --seed 1 --episodes 5000 --eval-runs 0 >/dev/null
  mv "$scratch/pure-rl-$density.curve.csv" "$curve"
  mv "$scratch/pure-rl-$density.json" "$planner"
  say "$planner trained ($(wc -c <"$planner") bytes)"
done
