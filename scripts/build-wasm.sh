#!/usr/bin/env bash
# Builds the WebAssembly core into web/wasm-pkg (ES module + .wasm), optimised with wasm-opt when
# a recent enough one is installed. `--dev` skips wasm-opt for a faster start.
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$HOME/.cargo/bin:$PATH"

profile=--release
optimise=1
if [ "${1:-}" = "--dev" ]; then optimise=0; fi

wasm-pack build rust-core/wasm $profile --target web --out-dir ../../web/wasm-pkg --out-name stride_wasm --no-pack >&2
wasm=web/wasm-pkg/stride_wasm_bg.wasm
# Debian 12's wasm-opt (binaryen 108) was seen to turn the externref table that wasm-bindgen sets
# up for rustc's reference-types output into a funcref table: the module then fails to start
# ("WebAssembly.Table.set(): Argument 1 is invalid"). Later binaryen releases are assumed to be
# fixed (untested here); with an older one rustc's output is kept as it is.
opt_version=$(wasm-opt --version 2>/dev/null | awk '{print $3}' || true)
if [ "$optimise" = 1 ] && [ "${opt_version:-0}" -gt 108 ] 2>/dev/null; then
  wasm-opt -O3 --all-features "$wasm" -o "$wasm.opt" && mv "$wasm.opt" "$wasm"
elif [ "$optimise" = 1 ]; then
  echo "build-wasm: wasm-opt ${opt_version:-absent} is the version seen to break the module, skipping it" >&2
fi
printf 'build-wasm: %s (%s bytes, %s gzipped)\n' "$wasm" "$(wc -c <"$wasm")" "$(gzip -9c "$wasm" | wc -c)" >&2
