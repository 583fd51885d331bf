#!/usr/bin/env bash
# Builds the WebAssembly core into web/wasm-pkg (ES module + .wasm) and prints its size.
# `--dev` (`npm start`) builds with the ordinary release profile instead: quicker to rebuild, larger.
#
# Size (issue #7, figures in docs/benchmarks.md): the `wasm-release` profile of rust-core/Cargo.toml
# (opt-level "z" for all but the fuzzy engine, fat LTO, one codegen unit) and wasm-bindgen's
# --remove-name-section (the function names were a third of the file). wasm-opt is not run: with
# binaryen 132 -Oz the file gets 13% smaller but 7% larger gzipped, and Debian 12's binaryen 108
# turns the externref table that wasm-bindgen sets up into a funcref table, so the module fails
# to start ("WebAssembly.Table.set(): Argument 1 is invalid").
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$HOME/.cargo/bin:$PATH"

# `--bench` adds the crowd benchmark (`RawCrowdBench`, stride-wasm's feature `bench`) for
# `npm run bench:sim-wasm`; the page's module is built without it.
profile=wasm-release
features=()
for arg in "$@"; do
  case "$arg" in
    --dev) profile=release ;;
    --bench) features=(--features bench) ;;
    *) echo "build-wasm: unknown option $arg" >&2; exit 2 ;;
  esac
done
out=web/wasm-pkg
# From rust-core/: cargo reads rust-core/.cargo/config.toml (+simd128) only from there.
# The crates are at opt-level "z" except the fuzzy engine (stride-fuzzy, at 2 for its vectorised
# loops). `-inlinedefault-threshold=50` lowers the inliner's threshold at opt-level 2 only (225 by
# default), where inlining grew the engine's cold code (the FLL reader); `-inline-threshold`
# would also raise "z"'s 25 to 50 in every other crate (12 KB gzipped larger, docs/benchmarks.md).
# `--config` adds these to the rustflags of config.toml, not replacing them.
flags=()
if [ "$profile" = wasm-release ]; then
  flags=(--config 'target.wasm32-unknown-unknown.rustflags = ["-C", "llvm-args=-inlinedefault-threshold=50"]')
fi
(cd rust-core && cargo build --lib --profile "$profile" --target wasm32-unknown-unknown -p stride-wasm "${features[@]}" "${flags[@]}" >&2)
# wasm-bindgen directly rather than wasm-pack build: wasm-pack cannot pass --remove-name-section.
wasm-bindgen --target web --out-dir "$out" --out-name stride_wasm \
  --remove-name-section --remove-producers-section \
  "rust-core/target/wasm32-unknown-unknown/$profile/stride_wasm.wasm"
wasm=$out/stride_wasm_bg.wasm
printf 'build-wasm: %s (%s bytes, %s gzipped)\n' "$wasm" "$(wc -c <"$wasm")" "$(gzip -9c "$wasm" | wc -c)" >&2
