#!/usr/bin/env bash
# Maintainers only (not CI: it downloads a package). Rebuilds the built-in
# stylised face from MediaPipe's canonical face mesh (npm @mediapipe/face_mesh
# 0.4.1657299874, Apache-2.0) and reports any difference from the files
# committed in src/face/models/mediapipe-canonical/.
#
#   tools/rebuild-mediapipe.sh           rebuild into a temporary folder and compare
#   tools/rebuild-mediapipe.sh --write   and then replace the committed files
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
cd "$root"

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
echo "== fetching @mediapipe/face_mesh 0.4.1657299874"
(cd "$work" && npm pack --silent @mediapipe/face_mesh@0.4.1657299874 >/dev/null && tar -xzf mediapipe-face_mesh-0.4.1657299874.tgz)
python3 tools/mediapipe_canonical.py "$work/package" "$work/canonical"

# The canonical mesh is coarse where it matters most (its lips are a few
# triangles tall): 5 rounds of smoothing take out its facets and keep the
# lips' shape, where the default 20 flatten them.
echo "== importing (the canonical mesh is a mask: curves end where it does; no photo: the texture is painted)"
cargo build --release --quiet
out="$work/out"
mkdir -p "$out"
./target/release/pdeface import \
  --mesh "$work/canonical/canonical.obj" --landmarks "$work/canonical/canonical.landmarks.json" \
  --follow-mesh-edge --paint --scan-smoothing 5 \
  --name mediapipe-canonical \
  --attribution "The canonical face mesh of MediaPipe (@mediapipe/face_mesh 0.4.1657299874), Copyright The MediaPipe Authors" \
  --license Apache-2.0 \
  -o "$out/mediapipe-canonical.json" --texture-output "$out/mediapipe-canonical.jpg" \
  --landmarks-output "$out/mediapipe-canonical.landmarks.json"

compare_rebuilt "$out" src/face/models/mediapipe-canonical "${1:-}" mediapipe-canonical.json mediapipe-canonical.jpg mediapipe-canonical.landmarks.json
