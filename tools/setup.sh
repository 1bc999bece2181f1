# Installs what the project needs and is missing; quick when all is there.
# Sourced by tools/test.sh and tools/demo.sh.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export PATH="$HOME/.cargo/bin:$PATH"

ensure_wasm_target() {
  if ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
    echo "setup: adding the wasm32-unknown-unknown target"
    rustup target add wasm32-unknown-unknown
  fi
}

# wasm-bindgen-cli at exactly the wasm-bindgen version in Cargo.lock. Without
# --locked: with it, resolution fails on a crate the registry lacks.
ensure_wasm_bindgen() {
  local want
  want="$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/version = |"/, ""); print; exit }' "$root/Cargo.lock")"
  if [ -z "$want" ]; then
    echo "setup: Cargo.lock names no wasm-bindgen" >&2
    return 1
  fi
  local have=""
  if command -v wasm-bindgen-test-runner >/dev/null 2>&1 && command -v wasm-bindgen >/dev/null 2>&1; then
    have="$(wasm-bindgen --version | awk '{ print $2 }')"
  fi
  if [ "$have" != "$want" ]; then
    echo "setup: installing wasm-bindgen-cli $want (found '${have:-none}'); this takes a few minutes once"
    cargo install wasm-bindgen-cli --version "$want" --force
  fi
}

ensure_node() {
  if ! command -v node >/dev/null 2>&1; then
    echo "setup: installing Node.js from Debian"
    apt-get update -qq && apt-get install -y -qq nodejs npm
  fi
}

# Compares the rebuilt files FILE... in folder OUT with those committed in
# folder COMMITTED, printing "same" or "differs" for each; with --write as
# MODE, copies the rebuilt ones over. Returns 1 when any differs (and not
# writing). Used by the maintainers' rebuild scripts.
compare_rebuilt() {
  local out="$1" committed="$2" mode="$3"
  shift 3
  local status=0 f
  mkdir -p "$committed"
  for f in "$@"; do
    if cmp -s "$out/$f" "$committed/$f"; then
      echo "same:    $f"
    else
      echo "differs: $f"
      status=1
    fi
  done
  if [ "$mode" = "--write" ]; then
    for f in "$@"; do cp "$out/$f" "$committed/$f"; done
    echo "wrote the rebuilt files into $committed/"
    status=0
  fi
  return $status
}

# The npm tools of package.json (binaryen's wasm-opt, playwright-core), as
# package-lock.json pins them; again when the lock changes.
ensure_npm_deps() {
  local stamp="$root/node_modules/.package-lock.json"
  if [ ! -f "$stamp" ] || [ "$root/package-lock.json" -nt "$stamp" ]; then
    echo "setup: installing the npm tools (npm ci)"
    (cd "$root" && npm ci --no-audit --no-fund --loglevel=error)
  fi
}

# Debian's Chromium for the browser tests (never a downloaded browser), and
# Mesa's software Vulkan and GL for offscreen rendering with no GPU.
ensure_browser_and_gpu() {
  local missing=()
  [ -x /usr/bin/chromium ] || missing+=(chromium)
  compgen -G "/usr/share/vulkan/icd.d/lvp_icd.*.json" >/dev/null || missing+=(mesa-vulkan-drivers)
  ldconfig -p | grep -c libvulkan.so.1 >/dev/null || missing+=(libvulkan1)
  ldconfig -p | grep -c libEGL_mesa.so.0 >/dev/null || missing+=(libegl1 libegl-mesa0 libgl1-mesa-dri)
  if [ ${#missing[@]} -gt 0 ]; then
    echo "setup: installing from Debian: ${missing[*]}"
    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}" >/dev/null
  fi
  # Mesa warns on every start without it.
  export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-/tmp}"
}
