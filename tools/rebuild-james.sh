#!/usr/bin/env bash
# Maintainers only (not CI: it downloads a package). Rebuilds the default face
# from menpo3d 0.8.6's james scan and reports any difference from the files
# committed in src/face/models/james/.
#
#   tools/rebuild-james.sh           rebuild into a temporary folder and compare
#   tools/rebuild-james.sh --write   and then replace the committed files
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
cd "$root"

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
echo "== fetching menpo3d 0.8.6 (its source archive ships james.obj, james.jpg, james.ljson)"
python3 -m venv "$work/venv"
# Its setup.py wants numpy and cython even to report its metadata.
"$work/venv/bin/pip" install --quiet wheel setuptools numpy cython
"$work/venv/bin/pip" download --quiet --no-deps --no-build-isolation menpo3d==0.8.6 -d "$work"
tar -xzf "$work"/menpo3d-0.8.6.tar.gz -C "$work"
data="$work/menpo3d-0.8.6/menpo3d/data"

echo "== importing"
cargo build --release --quiet
out="$work/out"
mkdir -p "$out"
./target/release/pdeface import \
  --mesh "$data/james.obj" --landmarks "$data/james.ljson" --texture "$data/james.jpg" --units mm \
  --name james \
  --attribution "The james scan of menpo3d 0.8.6, Copyright (c) 2014, Imperial College London and others" \
  --license BSD-3-Clause \
  -o "$out/james.json" --texture-output "$out/james.jpg" --landmarks-output "$out/james.landmarks.json"

compare_rebuilt "$out" src/face/models/james "${1:-}" james.json james.jpg james.landmarks.json
