#!/usr/bin/env bash
# Assemble the static site into site/ (gitignored):
#   site/**.html|js|css|svg  from www/, keeping its folders (ui/, charts/, views/, work/)
#   site/vendor/             uPlot.esm.js and uPlot.min.css from node_modules/uplot/dist/
#   site/pkg/                the wasm-pack output (wasm-pack build --target web), copied from pkg/
#   site/_headers            Netlify / Cloudflare Pages headers, generated from pkg-config/headers.json
#   site/sw.js               the service worker (www/sw.js) with the list of every file above and
#                            a version hashed from them (scripts/sw-manifest.mjs): offline use
# The wasm package is built separately; this script only copies it.
# Environment: PKG_DIR overrides the package directory (default: pkg/).
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
SITE="$ROOT/site"
PKG_DIR="${PKG_DIR:-$ROOT/pkg}"
UPLOT="$ROOT/node_modules/uplot/dist"

die() { echo "build-site: $*" >&2; exit 1; }

[ -f "$ROOT/www/index.html" ] || die "www/index.html not found"
if [ ! -f "$UPLOT/uPlot.esm.js" ] || [ ! -f "$UPLOT/uPlot.min.css" ]; then
  die "uPlot is missing from node_modules/uplot/dist. Run 'npm install' in $ROOT first."
fi
if [ ! -f "$PKG_DIR/gpsnoise.js" ] || [ ! -f "$PKG_DIR/gpsnoise_bg.wasm" ]; then
  die "the WebAssembly package is missing: expected $PKG_DIR/gpsnoise.js and $PKG_DIR/gpsnoise_bg.wasm.
Build it first with:  wasm-pack build --target web   (in $ROOT), then run this script again."
fi
command -v node >/dev/null || die "node is needed (to write _headers)"
node "$ROOT/scripts/headers.mjs" --check "$ROOT/pkg-config/_headers" || die "pkg-config/_headers is stale (see above)"

rm -rf "$SITE"
mkdir -p "$SITE/vendor" "$SITE/pkg"

# Front end: every html, js, css and svg file of www/, at the same path below site/.
(cd "$ROOT/www" && find . -type f \( -name '*.html' -o -name '*.js' -o -name '*.css' -o -name '*.svg' \)) | while IFS= read -r f; do
  mkdir -p "$SITE/$(dirname "$f")"
  cp "$ROOT/www/$f" "$SITE/$f"
done

cp "$UPLOT/uPlot.esm.js" "$UPLOT/uPlot.min.css" "$SITE/vendor/"
[ -f "$ROOT/node_modules/uplot/LICENSE" ] && cp "$ROOT/node_modules/uplot/LICENSE" "$SITE/vendor/uPlot.LICENSE.txt"

# The wasm package: the JS glue, the wasm, and its typings/metadata (no .gitignore).
find "$PKG_DIR" -maxdepth 1 -type f \( -name '*.js' -o -name '*.wasm' -o -name '*.d.ts' -o -name 'package.json' \) -exec cp {} "$SITE/pkg/" \;

node "$ROOT/scripts/headers.mjs" > "$SITE/_headers"
version=$(node "$ROOT/scripts/sw-manifest.mjs" "$SITE")

n=$(find "$SITE" -type f | wc -l)
size=$(du -sh "$SITE" | cut -f1)
echo "build-site: wrote $n files ($size) to $SITE (offline cache version $version)"
