#!/usr/bin/env bash
# The project's main job until the web demo lands: builds the `pdeface` CLI
# and writes the default face as a mesh you can open in Blender or MeshLab.
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
cd "$root"

cargo build --release --quiet
mkdir -p out
./target/release/pdeface curves -o out/curves.json
./target/release/pdeface mesh --format obj -o out/face.obj
./target/release/pdeface mesh --format json -o out/face.json
echo "wrote out/face.obj (welded mesh, normals, texture coordinates), out/face.json and out/curves.json"
echo "open out/face.obj in Blender or MeshLab; see 'target/release/pdeface --help' for more"
