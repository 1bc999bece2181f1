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
cp src/face/models/james/james.jpg out/face.jpg
cat > out/face.mtl <<'MTL'
newmtl face
Kd 1 1 1
map_Kd face.jpg
MTL
echo "wrote out/face.obj (the default face, james: welded mesh, normals, texture coordinates),"
echo "      out/face.jpg (its texture, baked in the surface's (U, V) domain), out/face.json and out/curves.json"
echo "open out/face.obj in Blender or MeshLab; see 'target/release/pdeface --help' for more"
