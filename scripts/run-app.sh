#!/usr/bin/env bash
# One command from a fresh machine to the page: installs what is missing, builds, serves
# on 127.0.0.1 and prints the URL. PORT=8080 by default.
set -euo pipefail
source "$(dirname "$0")/env.sh"
cd "$ROOT"
bash scripts/setup.sh app
bash scripts/build.sh
exec node scripts/serve.mjs --port "${PORT:-8080}"
