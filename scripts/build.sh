#!/usr/bin/env bash
# Builds the CLI (target/release/gpsnoise), the wasm package (pkg/) and the static site (site/).
set -euo pipefail
source "$(dirname "$0")/env.sh"
cd "$ROOT"
say "cargo build --release (CLI)"
cargo build --release --locked --bin gpsnoise
say "wasm-pack build (pkg/)"
# wasm-opt is npm's binaryen 132 on PATH (node_modules/.bin), never Debian's.
wasm-pack --quiet build --target web --release --out-dir pkg --no-pack
cp pkg-config/package.json pkg/package.json
cp pkg-config/README.md pkg/README.md
say "site/"
bash scripts/build-site.sh
