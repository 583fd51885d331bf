#!/usr/bin/env bash
# Every check of the project, in order, stopping at the first failure (`npm test`).
set -euo pipefail
shopt -s inherit_errexit 2>/dev/null || true
cd "$(dirname "$0")/.."
export PATH="$HOME/.cargo/bin:$PATH"
export CHROMEDRIVER=${CHROMEDRIVER:-/usr/bin/chromedriver}
# How long the wasm-bindgen test runner waits on one WebDriver poll of the page, s (its default
# is 20). The longest core test runs a few seconds in Chromium; on a loaded 2-core machine one
# poll behind a busy page took longer than 20 s once and failed a run whose tests all passed.
export WASM_BINDGEN_TEST_TIMEOUT=${WASM_BINDGEN_TEST_TIMEOUT:-120}
# Property tests use random seeds while developing; in CI one fixed seed keeps a run repeatable.
if [ "${CI:-}" = true ]; then export PROPTEST_RNG_SEED=${PROPTEST_RNG_SEED:-20261214}; fi

step() { printf '\n=== %s\n' "$*" >&2; }

# Every runner's output is kept so that the last line can add up what ran.
log_dir=$(mktemp -d)
trap 'rm -rf "$log_dir"' EXIT
keep() { local name=$1; shift; "$@" 2>&1 | tee "$log_dir/$name.log"; }

step "cargo fmt --check"
cargo fmt --manifest-path rust-core/Cargo.toml --all -- --check

step "cargo clippy -D warnings"
cargo clippy --manifest-path rust-core/Cargo.toml --workspace --all-targets -- -D warnings

step "pure-RL planners into public/planners (generated, not in git: the tests and the page load them)"
bash scripts/build-planners.sh

step "cargo test (native)"
keep cargo-native cargo test --manifest-path rust-core/Cargo.toml --workspace

step "soak: a million agent-steps of the crowd simulation (release; ignored in the debug run above)"
keep cargo-soak cargo test --manifest-path rust-core/Cargo.toml --release -p stride-core --test crowd_soak -- --ignored

step "fuzz: every reader of outside data on 10,000 mutated real files each (release; ignored in the debug run above)"
# Scene, policy, motion database, pure-RL planner, glTF/GLB and BVH (rust-core/core/tests/reader_fuzz):
# a panic, a case over 1 s or an allocation over its cap fails, printing the case to rerun.
keep cargo-fuzz cargo test --manifest-path rust-core/Cargo.toml --release -p stride-core --test reader_fuzz -- --ignored --nocapture

step "wasm-pack test --headless --chrome (the core's tests as WebAssembly in Chromium)"
# webdriver.json passes --no-sandbox etc. to Chromium (root in CI has no sandbox).
# The core's library tests run in three pages: one page runs its tests back to back without
# giving the renderer a break, and Chromium's driver gives up on a renderer busy for 30 s; the
# whole debug suite takes about 20 s alone and twice that on a loaded 2-core machine. (Its
# integration tests are native only.)
keep "wasm-core-motion" bash -c "cd rust-core/core && wasm-pack test --headless --chrome -- --lib -- motion::"
keep "wasm-core-sim" bash -c "cd rust-core/core && wasm-pack test --headless --chrome -- --lib -- sim::"
keep "wasm-core-rest" bash -c "cd rust-core/core && wasm-pack test --headless --chrome -- --lib -- --skip motion:: --skip sim::"
for crate in fuzzy error wasm; do
  keep "wasm-$crate" bash -c "cd rust-core/$crate && wasm-pack test --headless --chrome"
done

step "build the WebAssembly core"
bash scripts/build-wasm.sh

step "TypeScript type check"
npx tsc --noEmit -p tsconfig.json

step "vitest: unit, browser mode and end-to-end (headless Chromium)"
npx vite build --logLevel warn
npx vitest run --reporter=default --reporter=json --outputFile.json="$log_dir/vitest.json"

# One plain closing line over every runner: cargo's "test result" lines and vitest's JSON report.
node scripts/sum-test-results.mjs "$log_dir"
