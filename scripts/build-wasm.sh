#!/usr/bin/env bash
# Builds the WebAssembly core into web/wasm-pkg (ES module + .wasm), optimised with Debian's
# wasm-opt when it is installed. `--dev` skips wasm-opt for a faster start.
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$HOME/.cargo/bin:$PATH"

profile=--release
optimise=1
if [ "${1:-}" = "--dev" ]; then optimise=0; fi

wasm-pack build rust-core/wasm $profile --target web --out-dir ../../web/wasm-pkg --out-name stride_wasm --no-pack >&2
wasm=web/wasm-pkg/stride_wasm_bg.wasm
if [ "$optimise" = 1 ] && command -v wasm-opt >/dev/null; then
  wasm-opt -O3 --enable-bulk-memory --enable-nontrapping-float-to-int --enable-sign-ext --enable-mutable-globals \
    "$wasm" -o "$wasm.opt" && mv "$wasm.opt" "$wasm"
fi
printf 'build-wasm: %s (%s bytes, %s gzipped)\n' "$wasm" "$(wc -c <"$wasm")" "$(gzip -9c "$wasm" | wc -c)" >&2
