#!/usr/bin/env bash
# The crowd benchmark natively and as WebAssembly in Chromium on the same scene, one after the
# other in one run (`npm run bench:sim-wasm`): `stride bench sim` (release), then
# tests/browser/sim-bench.test.ts on the release WebAssembly build; prints both medians, the
# ratio, and whether both walked the same (the state hashes of the last round: they differ in a
# large crowd, see docs/benchmarks.md). Wall times on a shared machine: run it several times.
# The module it builds has the benchmark in it (`build-wasm.sh --bench`); `npm run build:wasm`
# afterwards builds the page's again.
# Settings: AGENTS=1000 OBSTACLES=50 STEPS=300 ROUNDS=3 SEED=1 WARMUP=60.
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$HOME/.cargo/bin:$PATH"
agents=${AGENTS:-1000} obstacles=${OBSTACLES:-50} steps=${STEPS:-300} rounds=${ROUNDS:-3}
seed=${SEED:-1} warmup=${WARMUP:-60}
cargo build --release --quiet --manifest-path rust-core/Cargo.toml -p stride-cli
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
rust-core/target/release/stride bench sim --agents "$agents" --obstacles "$obstacles" --steps "$steps" \
  --rounds "$rounds" --seed "$seed" --warmup "$warmup" --feet both --json > "$work/native.json"
bash scripts/build-wasm.sh --bench
VITE_STRIDE_SIM_BENCH="$agents $obstacles $steps $rounds $seed $warmup" \
  npx vitest run --project browser tests/browser/sim-bench.test.ts | tee "$work/wasm.log" >&2
grep -o 'sim-bench-wasm {.*}' "$work/wasm.log" | sed 's/^sim-bench-wasm //' > "$work/wasm.jsonl"
node - "$work/native.json" "$work/wasm.jsonl" <<'JS'
const fs = require('fs');
const native = JSON.parse(fs.readFileSync(process.argv[2], 'utf8')).runs;
const wasm = fs.readFileSync(process.argv[3], 'utf8').trim().split('\n').filter(Boolean).map((l) => JSON.parse(l));
for (const n of native) {
  const w = wasm.find((x) => x.measure_feet === n.measure_feet);
  const feet = n.measure_feet ? 'on ' : 'off';
  if (!w) { console.log(`feet ${feet}: no WebAssembly figure`); process.exitCode = 1; continue; }
  const cpu = n.cpu_ns_per_agent_step == null ? '' : ` (CPU time ${n.cpu_ns_per_agent_step.toFixed(0)} ns)`;
  console.log(`${n.agents} agents, ${n.obstacles} obstacles, foot-skate ${feet}: native ${n.ns_per_agent_step.toFixed(0)} ns${cpu}, ` +
    `wasm in Chromium ${w.ns_per_agent_step.toFixed(0)} ns per agent-step (medians of ${n.rounds} rounds x ${n.steps} steps): ` +
    `wasm / native ${(w.ns_per_agent_step / n.ns_per_agent_step).toFixed(2)}x; ` +
    `same walk: ${n.state_hash === w.state_hash ? 'yes' : `NO (native ${n.state_hash}, wasm ${w.state_hash})`}`);
}
JS
