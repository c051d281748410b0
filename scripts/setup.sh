#!/usr/bin/env bash
# Installs what is missing, and nothing that is already there at the right version.
#   scripts/setup.sh app    Rust wasm target, wasm-bindgen-cli, wasm-pack, npm packages
#   scripts/setup.sh test   the above, plus Debian's Chromium and a Python venv for the
#                           reference scripts and benchmarks
# Assumes what a fresh machine has: Rust via rustup, Node 20 with npm, Python 3.11.
set -euo pipefail
source "$(dirname "$0")/env.sh"
cd "$ROOT"
mode="${1:-app}"

if ! rustup target list --installed 2>/dev/null | grep -qx wasm32-unknown-unknown; then
  say "rustup target add wasm32-unknown-unknown"
  rustup target add wasm32-unknown-unknown
fi
if [ "$(wasm-bindgen --version 2>/dev/null | awk '{print $2}')" != "$WASM_BINDGEN_VERSION" ]; then
  say "cargo install wasm-bindgen-cli $WASM_BINDGEN_VERSION (about 5 min, once)"
  cargo install wasm-bindgen-cli --version "$WASM_BINDGEN_VERSION" --force
fi
if [ "$(wasm-pack --version 2>/dev/null | awk '{print $2}')" != "$WASM_PACK_VERSION" ]; then
  say "cargo install wasm-pack $WASM_PACK_VERSION (about 6 min, once)"
  cargo install wasm-pack --version "$WASM_PACK_VERSION" --force
fi
# npm: uPlot (vendored into the site), binaryen's wasm-opt 132, playwright-core, typescript (tsc).
if [ ! -f node_modules/.package-lock.json ] || ! cmp -s package-lock.json node_modules/.gpsnoise-lock; then
  say "npm ci"
  npm ci --no-audit --no-fund
  cp package-lock.json node_modules/.gpsnoise-lock
fi

if [ "$mode" = test ]; then
  if ! command -v chromium >/dev/null; then
    say "apt-get install chromium (browser tests)"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null
  fi
  req=tests/reference/requirements.txt
  if [ ! -x .venv/bin/python ] || ! cmp -s "$req" .venv/.gpsnoise-req; then
    say "python venv (.venv) from $req"
    python3 -m venv .venv
    .venv/bin/pip install -q --disable-pip-version-check -r "$req"
    cp "$req" .venv/.gpsnoise-req
  fi
fi
