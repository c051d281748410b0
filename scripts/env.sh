# Sourced by the other scripts: paths and pinned versions. Nothing here installs anything.
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export PATH="$HOME/.cargo/bin:$ROOT/node_modules/.bin:$ROOT/.venv/bin:$PATH"
# wasm-bindgen-cli must equal the wasm-bindgen in Cargo.lock exactly.
WASM_BINDGEN_VERSION="$(awk '/^name = "wasm-bindgen"$/{getline; gsub(/version = |"/, ""); print}' "$ROOT/Cargo.lock")"
WASM_PACK_VERSION="0.15.1"
say() { printf '\033[1m== %s\033[0m\n' "$*" >&2; }
