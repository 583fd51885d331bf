#!/usr/bin/env bash
# Installs what Stride needs, from the ordinary registries only, and does nothing when it is all
# present. Called by `npm start` and `npm test`; safe to run again at any time.
#   - rustup target wasm32-unknown-unknown
#   - wasm-pack and the wasm-bindgen CLI (the version Cargo.lock pins) with `cargo install`
#     (the npm wasm-pack package downloads a binary at install time, which fails offline)
#   - Debian's chromium, chromium-driver and binaryen (wasm-opt) when root and apt exist
#   - node_modules with `npm ci` when missing or older than package-lock.json
set -euo pipefail
cd "$(dirname "$0")/.."

say() { printf 'setup: %s\n' "$*" >&2; }
die() { say "$*"; exit 1; }

export PATH="$HOME/.cargo/bin:$PATH"

command -v node >/dev/null || die "Node.js 20 or newer is required (https://nodejs.org or Debian's nodejs)."
node_major=$(node -p 'process.versions.node.split(".")[0]')
[ "$node_major" -ge 20 ] || die "Node.js 20 or newer is required, found $(node --version)."
command -v cargo >/dev/null || die "Rust is required: install rustup (https://rustup.rs), then run this again."

# --- Rust: the WebAssembly target --------------------------------------------------------------
if command -v rustup >/dev/null; then
  if ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
    say "adding the wasm32-unknown-unknown target"
    rustup target add wasm32-unknown-unknown
  fi
else
  say "rustup not found: make sure the wasm32-unknown-unknown target is installed"
fi

# --- Rust tools: wasm-pack and the matching wasm-bindgen CLI -----------------------------------
if ! command -v wasm-pack >/dev/null; then
  say "installing wasm-pack with cargo (a few minutes, once)"
  cargo install wasm-pack --locked || cargo install wasm-pack
fi
bindgen_version=$(awk '/^name = "wasm-bindgen"$/{getline; gsub(/version = |"/, ""); print; exit}' rust-core/Cargo.lock)
[ -n "$bindgen_version" ] || die "cannot read the wasm-bindgen version from rust-core/Cargo.lock"
if [ "$(wasm-bindgen --version 2>/dev/null | awk '{print $2}')" != "$bindgen_version" ]; then
  say "installing wasm-bindgen-cli $bindgen_version with cargo (a few minutes, once)"
  # --locked can fail when a pinned dependency was yanked from the registry; retry unlocked.
  cargo install wasm-bindgen-cli --version "$bindgen_version" --locked \
    || cargo install wasm-bindgen-cli --version "$bindgen_version" --force
fi

# --- Debian packages: a browser and its driver for the tests, wasm-opt for small builds --------
missing=()
[ -x /usr/bin/chromium ] || missing+=(chromium)
[ -x /usr/bin/chromedriver ] || missing+=(chromium-driver)
command -v wasm-opt >/dev/null || missing+=(binaryen)
if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
    say "installing Debian packages: ${missing[*]}"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}" >/dev/null
  else
    say "missing: ${missing[*]}. Install them (Debian: sudo apt-get install ${missing[*]});"
    say "the browser tests need /usr/bin/chromium and /usr/bin/chromedriver, wasm-opt is optional."
  fi
fi

# --- npm packages --------------------------------------------------------------------------------
if [ ! -d node_modules ] || [ package-lock.json -nt node_modules/.package-lock.json ]; then
  say "installing npm packages (npm ci)"
  npm ci --no-audit --no-fund
fi
