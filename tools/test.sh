#!/usr/bin/env bash
# Runs every test of the project, installing what is missing first.
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
cd "$root"

ensure_wasm_target
ensure_node
ensure_wasm_bindgen
ensure_npm_deps
ensure_browser_and_gpu

# Each stage says how long the one before it took, so a slow CI run shows
# where its minutes went (the whole run must stay well under CI's limit).
stage_name="setup"
stage_start=0
stage() {
  echo "   ($stage_name: $((SECONDS - stage_start)) s)"
  stage_name="$1"
  stage_start=$SECONDS
  echo "== $1"
}
trap 'echo "   ($stage_name: $((SECONDS - stage_start)) s; all: $SECONDS s)"' EXIT

stage "format and lints"
cargo fmt --check
cargo clippy --all-targets --quiet -- -D warnings
for features in "" web webgpu webgl "webgl,cpu-mesh"; do
  cargo clippy --lib --target wasm32-unknown-unknown --no-default-features --features "$features" --quiet -- -D warnings
done

# Each benchmark run once (criterion's test mode), so that one that no
# longer runs fails here. In the fuzz stage's profile (optimised, no LTO),
# whose dependencies that stage then reuses: `cargo bench` itself builds
# with LTO, which took 7 of CI's minutes.
stage "the benchmarks run once each"
cargo test --benches --profile fuzz --quiet

# The wasm runner takes no --quiet. Only the test targets that have wasm
# tests: the others are native-only (CLI, proptest, source checks).
stage "wasm tests under Node (variant: solver)"
# With simd128, as the variants are built: its kernels (src/pde/gemm.rs) are tested too.
features="$(python3 tools/variant.py solver features)"
RUSTFLAGS="-C target-feature=+simd128" cargo test --target wasm32-unknown-unknown --no-default-features --features "$features" --lib --test face_surface

stage "the wasm variants and the npm package (sizes against wasm-pack.toml's budgets)"
python3 tools/build.py

stage "browser tests in headless Chromium (WebGPU and WebGL2), the demo page, the packed tarball"
node --test --test-concurrency=1 tests/browser/

stage "native tests (unit, integration, CLI, properties, reference images, doc)"
cargo test --quiet
# The library as the widget's wasm has it: no default features (so no
# exact-json: model numbers read through serde_json's faster parse).
cargo test --quiet --lib --no-default-features

# Issue 31's bar: 6 of 6 from the front at p >= 0.5, neutral as neutral,
# 4 of 6 at 20 degrees. All of it is asserted but disgust from the front,
# which the classifier has never read on james (issue 31's note): that miss
# is printed as not met, and the judge says so when it stops missing.
stage "the expression judge: face-api's classifier reads james (issue 31's bar, disgust from the front excepted)"
node tools/judge-expressions.mjs --cli target/debug/pdeface --assert --except disgust

stage "hostile input, fuzzed: 100 000 cases per target, optimised with overflow checks"
PDE_FACE_FUZZ_CASES=100000 cargo test --profile fuzz --quiet --test hostile_input
