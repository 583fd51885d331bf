#!/usr/bin/env bash
# Every check of the project, in order, stopping at the first failure (`npm test`).
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$HOME/.cargo/bin:$PATH"
export CHROMEDRIVER=${CHROMEDRIVER:-/usr/bin/chromedriver}

step() { printf '\n=== %s\n' "$*" >&2; }

step "cargo fmt --check"
cargo fmt --manifest-path rust-core/Cargo.toml --all -- --check

step "cargo clippy -D warnings"
cargo clippy --manifest-path rust-core/Cargo.toml --workspace --all-targets -- -D warnings

step "cargo test (native)"
cargo test --manifest-path rust-core/Cargo.toml --workspace

step "wasm-pack test --headless --chrome (the core's tests as WebAssembly in Chromium)"
# webdriver.json passes --no-sandbox etc. to Chromium (root in CI has no sandbox).
for crate in core wasm; do
  (cd "rust-core/$crate" && wasm-pack test --headless --chrome)
done

step "build the WebAssembly core"
bash scripts/build-wasm.sh

step "TypeScript type check"
npx tsc --noEmit -p tsconfig.json

step "vitest: unit, browser mode and end-to-end (headless Chromium)"
npx vite build --logLevel warn
npx vitest run
