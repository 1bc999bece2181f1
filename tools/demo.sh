#!/usr/bin/env bash
# The demo: builds the wasm variants and the npm package when missing or
# older than the sources, then serves www/ on 127.0.0.1 and prints the URL.
#   PORT=8080 (default)
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
cd "$root"

ensure_wasm_target
ensure_node
ensure_wasm_bindgen
ensure_npm_deps

stamp=pkg/sizes.json
if [ ! -f "$stamp" ] || [ -n "$(find src Cargo.toml Cargo.lock wasm-pack.toml -newer "$stamp" -print -quit)" ]; then
  echo "demo: building the wasm variants and the package (a few minutes the first time)"
  python3 tools/build.py
fi
exec node tools/serve.mjs "${PORT:-8080}"
