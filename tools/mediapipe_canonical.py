#!/usr/bin/env python3
"""Maintainers only: extracts MediaPipe's canonical face mesh for the importer.

    tools/mediapipe_canonical.py PACKAGE_DIR OUT_DIR

PACKAGE_DIR is the unpacked npm package @mediapipe/face_mesh 0.4.1657299874
(Apache-2.0). Its face_mesh_solution_packed_assets.data holds, among others,
geometry_pipeline_metadata_landmarks.binarypb: a GeometryPipelineMetadata
protobuf whose canonical_mesh (field 1) is a Mesh3d with vertex_buffer
(field 3, floats x, y, z, u, v per vertex) and index_buffer (field 4,
uint32 triangles), packed or not. Writes OUT_DIR/canonical.obj (centimetres, as
MediaPipe's canonical face is) and OUT_DIR/canonical.landmarks.json (named
points for `pdeface import`, from MediaPipe's documented landmark vertices).
"""
import json
import pathlib
import re
import struct
import sys

ASSET = "geometry_pipeline_metadata_landmarks.binarypb"

# Named points of pde-face's importer, as MediaPipe face-mesh vertices (a list
# is averaged). "right" is the face's own right; sides are checked again by the
# importer. The brows' ends are the middle of each end (MediaPipe's lower brow
# contour, 46/55 and 276/285, with the upper, 70/107 and 300/336), their tops
# on the upper contour: from the upper contour alone the brows were 3.3 mm
# tall, curves 23-26 crowded into that, and the surface made a ridge along the
# brows' top; the forehead's top is vertex 151, where the mask ends.
NAMED = {
    "chin": [152],
    "ear-right": [234], "ear-left": [454],
    "mouth-corner-right": [61], "mouth-corner-left": [291],
    "lip-line": [13, 14],
    "subnasale": [2],
    "nose-tip": [1],
    "eye-outer-right": [33], "eye-inner-right": [133],
    "eye-inner-left": [362], "eye-outer-left": [263],
    "upper-lid-right": [159], "lower-lid-right": [145],
    "upper-lid-left": [386], "lower-lid-left": [374],
    "brow-outer-right": [46, 70], "brow-inner-right": [55, 107],
    "brow-inner-left": [285, 336], "brow-outer-left": [276, 300],
    "brow-top-right": [105], "brow-top-left": [334],
    "forehead-top": [151],
}


def varint(buf, i):
    shift = value = 0
    while True:
        b = buf[i]
        i += 1
        value |= (b & 0x7F) << shift
        shift += 7
        if b < 0x80:
            return value, i


def fields(buf):
    """(field number, wire type, value) of a protobuf message, one level deep."""
    i = 0
    while i < len(buf):
        key, i = varint(buf, i)
        number, wire = key >> 3, key & 7
        if wire == 0:
            value, i = varint(buf, i)
        elif wire == 2:
            n, i = varint(buf, i)
            value, i = buf[i:i + n], i + n
        elif wire == 5:
            value, i = buf[i:i + 4], i + 4
        elif wire == 1:
            value, i = buf[i:i + 8], i + 8
        else:
            raise ValueError(f"unsupported wire type {wire}")
        yield number, wire, value


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    package, out = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
    loader = (package / "face_mesh_solution_packed_assets_loader.js").read_text()
    entry = re.search(r'"filename":\s*"[^"]*' + re.escape(ASSET) + r'",\s*"start":\s*(\d+),\s*"end":\s*(\d+)', loader)
    if not entry:
        sys.exit(f"{ASSET} is not listed in the package's asset loader")
    start, end = int(entry.group(1)), int(entry.group(2))
    blob = (package / "face_mesh_solution_packed_assets.data").read_bytes()[start:end]
    mesh = next(v for n, w, v in fields(blob) if n == 1 and w == 2)
    vertex_buffer, index_buffer = b"", []
    for n, w, v in fields(mesh):
        if n == 3 and w in (2, 5):  # packed, or one float per field
            vertex_buffer += v
        elif n == 4 and w == 0:
            index_buffer.append(v)
        elif n == 4 and w == 2:
            j = 0
            while j < len(v):
                x, j = varint(v, j)
                index_buffer.append(x)
    floats = struct.unpack(f"<{len(vertex_buffer) // 4}f", vertex_buffer)
    vertices = [floats[k:k + 5] for k in range(0, len(floats), 5)]
    if len(vertices) != 468 or len(index_buffer) % 3:
        sys.exit(f"unexpected mesh: {len(vertices)} vertices, {len(index_buffer)} indices")
    out.mkdir(parents=True, exist_ok=True)
    with open(out / "canonical.obj", "w") as f:
        f.write("# MediaPipe canonical face mesh (@mediapipe/face_mesh 0.4.1657299874, Apache-2.0)\n")
        for x, y, z, _, _ in vertices:
            f.write(f"v {x} {y} {z}\n")
        for _, _, _, u, v in vertices:
            f.write(f"vt {u} {1.0 - v}\n")
        for k in range(0, len(index_buffer), 3):
            a, b, c = (i + 1 for i in index_buffer[k:k + 3])
            f.write(f"f {a}/{a} {b}/{b} {c}/{c}\n")
    named = {}
    for name, ids in NAMED.items():
        pts = [vertices[i][:3] for i in ids]
        named[name] = [sum(p[a] for p in pts) / len(pts) for a in range(3)]
    (out / "canonical.landmarks.json").write_text(json.dumps(named, indent=1) + "\n")
    print(f"wrote {out / 'canonical.obj'} ({len(vertices)} vertices, {len(index_buffer) // 3} triangles)")


if __name__ == "__main__":
    main()
