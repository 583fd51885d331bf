#!/usr/bin/env bash
# The fuzzy engine natively and as WebAssembly in Chromium, on the same engine and inputs, one
# after the other in one run: `../shared/fuzzy-reference/nav_bench.fll`, 10,000 inputs made by
# `stride fuzzy inputs` (the browser side makes the same rows in JavaScript).
set -euo pipefail
cd "$(dirname "$0")/.."
engine=../shared/fuzzy-reference/nav_bench.fll
[ -f "$engine" ] || { echo "bench-fuzzy-wasm: $engine is absent (the reference data beside the project)" >&2; exit 1; }
cargo build --release --quiet --manifest-path rust-core/Cargo.toml -p stride-cli
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
rust-core/target/release/stride fuzzy inputs "$engine" --count 10000 > "$work/inputs.csv"
for round in 1 2 3 4 5; do
  rust-core/target/release/stride fuzzy bench "$engine" "$work/inputs.csv" --runs 20 --json
done | sed 's/.*"ns_per_evaluation":\([0-9.]*\).*/\1/' | sort -n | sed -n 3p \
  | sed 's/^\(.*\)$/native: \1 ns per evaluation (median of 5 rounds x 20 runs x 10000 rows)/'
bash scripts/build-wasm.sh --bench
VITE_STRIDE_FUZZY_BENCH=1 npx vitest run --project browser tests/browser/fuzzy-bench.test.ts
