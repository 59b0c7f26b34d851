#!/usr/bin/env python3
"""Writes data/models/normal_mapped.glb: a 0.4 m square on glTF's ground plane (y = 0, normal +Y)
whose normal map is a 4 x 4 grid of hemispherical bumps, and whose base colour is a red/green
checkerboard (so a shader that took the base colour for the normal would show squares, not bumps).
No tangents are stored: lumis generates them from the UVs. Only the standard library is used.

    python3 data/models/normal_mapped_generator.py [out.glb]
"""
import json
import math
import struct
import sys
import zlib

SIZE = 128   # texture side, pixels
BUMPS = 4    # bumps per side


def png(width, height, rows):
    """8-bit RGB PNG from rows of bytes (top row first)."""
    raw = b"".join(b"\x00" + bytes(row) for row in rows)

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    header = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")


def normal_map():
    """Tangent-space normals, glTF's convention: +X right, +Y up in the image, +Z out."""
    cell = SIZE / BUMPS
    radius = 0.42 * cell
    rows = []
    for j in range(SIZE):
        row = []
        for i in range(SIZE):
            dx = (i + 0.5) % cell - cell / 2
            dy = (j + 0.5) % cell - cell / 2
            d2 = dx * dx + dy * dy
            if d2 < radius * radius:
                nz = math.sqrt(radius * radius - d2)
                n = (dx / radius, -dy / radius, nz / radius)  # image rows go down, +Y goes up
            else:
                n = (0.0, 0.0, 1.0)
            row += [max(0, min(255, round((c * 0.5 + 0.5) * 255))) for c in n]
        rows.append(row)
    return png(SIZE, SIZE, rows)


def checkerboard():
    rows = []
    for j in range(SIZE):
        row = []
        for i in range(SIZE):
            row += [220, 30, 30] if ((i // 16) + (j // 16)) % 2 == 0 else [30, 220, 30]
        rows.append(row)
    return png(SIZE, SIZE, rows)


def main(out_path):
    h = 0.2
    positions = [(-h, 0, -h), (h, 0, -h), (h, 0, h), (-h, 0, h)]
    normals = [(0, 1, 0)] * 4
    uvs = [(0, 0), (1, 0), (1, 1), (0, 1)]
    indices = [0, 3, 2, 0, 2, 1]  # counter-clockwise seen from +Y

    blobs = [
        b"".join(struct.pack("<3f", *p) for p in positions),
        b"".join(struct.pack("<3f", *n) for n in normals),
        b"".join(struct.pack("<2f", *t) for t in uvs),
        b"".join(struct.pack("<H", k) for k in indices),
        checkerboard(),
        normal_map(),
    ]
    binary, views = b"", []
    for blob in blobs:
        while len(binary) % 4:
            binary += b"\x00"
        views.append({"buffer": 0, "byteOffset": len(binary), "byteLength": len(blob)})
        binary += blob
    while len(binary) % 4:
        binary += b"\x00"
    for k in range(4):
        views[k]["target"] = 34962 if k < 3 else 34963

    gltf = {
        "asset": {"version": "2.0", "generator": "lumis data/models/normal_mapped_generator.py"},
        "scene": 0,
        "scenes": [{"name": "NormalMapped", "nodes": [0]}],
        "nodes": [{"name": "BumpyTile", "mesh": 0}],
        "meshes": [{"name": "BumpyTile", "primitives": [{
            "attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2}, "indices": 3, "material": 0}]}],
        "materials": [{"name": "Bumps", "pbrMetallicRoughness": {
            "baseColorTexture": {"index": 0}, "metallicFactor": 0.0, "roughnessFactor": 0.8},
            "normalTexture": {"index": 1}}],
        "samplers": [{"magFilter": 9729, "minFilter": 9987, "wrapS": 10497, "wrapT": 10497}],
        "textures": [{"sampler": 0, "source": 0}, {"sampler": 0, "source": 1}],
        "images": [{"name": "checker", "bufferView": 4, "mimeType": "image/png"},
                   {"name": "bumps", "bufferView": 5, "mimeType": "image/png"}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3",
             "min": [-h, 0, -h], "max": [h, 0, h]},
            {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3"},
            {"bufferView": 2, "componentType": 5126, "count": 4, "type": "VEC2"},
            {"bufferView": 3, "componentType": 5123, "count": 6, "type": "SCALAR"},
        ],
        "bufferViews": views,
        "buffers": [{"byteLength": len(binary)}],
    }
    text = json.dumps(gltf, separators=(",", ":")).encode()
    while len(text) % 4:
        text += b" "
    glb = struct.pack("<4sII", b"glTF", 2, 12 + 8 + len(text) + 8 + len(binary))
    glb += struct.pack("<I4s", len(text), b"JSON") + text + struct.pack("<I4s", len(binary), b"BIN\x00") + binary
    with open(out_path, "wb") as out:
        out.write(glb)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else __file__.replace("_generator.py", ".glb"))
