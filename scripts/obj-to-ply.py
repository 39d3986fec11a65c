#!/usr/bin/env python3
"""Writes a triangle OBJ (`v x y z`, `f i j k` only, as assets/bunny/bunny.obj) as a binary PLY in
the layout of the Stanford scans (bun_zipper.ply): float x y z, float confidence, float intensity,
then `list uchar int vertex_indices`. Made to test illum's PLY reader against its OBJ reader on the
same numbers: each coordinate is the OBJ's decimal text rounded once to the nearest f32
(crates/scene/tests/ply.rs checks every bit against the OBJ loader). Confidence and intensity are
constants (1 and 0.5): the source has none, they are there to be skipped.

    scripts/obj-to-ply.py IN.obj OUT.ply [--big-endian | --ascii]
"""
import struct
import sys
from decimal import Decimal


def f32(text):
    """The f32 nearest to the decimal `text`, rounded once (not through an f64 first)."""
    d = Decimal(text)
    guess = struct.unpack("<f", struct.pack("<f", float(text)))[0]
    bits = struct.unpack("<I", struct.pack("<f", guess))[0]
    best = guess
    for b in (bits - 1, bits + 1):
        cand = struct.unpack("<f", struct.pack("<I", b & 0xFFFFFFFF))[0]
        if abs(Decimal(cand) - d) < abs(Decimal(best) - d):
            best = cand
    return best, text


def main():
    src, dst = sys.argv[1], sys.argv[2]
    mode = sys.argv[3] if len(sys.argv) > 3 else "--little-endian"
    verts, faces = [], []
    for line in open(src):
        w = line.split()
        if not w or w[0].startswith("#"):
            continue
        if w[0] == "v":
            verts.append([f32(t) for t in w[1:4]])
        elif w[0] == "f":
            faces.append([int(t.split("/")[0]) - 1 for t in w[1:]])
    fmt = {"--little-endian": "binary_little_endian", "--big-endian": "binary_big_endian", "--ascii": "ascii"}[mode]
    head = (
        f"ply\nformat {fmt} 1.0\ncomment {src.split('/')[-1]} converted by illum's scripts/obj-to-ply.py\n"
        f"element vertex {len(verts)}\nproperty float x\nproperty float y\nproperty float z\n"
        "property float confidence\nproperty float intensity\n"
        f"element face {len(faces)}\nproperty list uchar int vertex_indices\nend_header\n"
    )
    with open(dst, "wb") as out:
        out.write(head.encode())
        if mode == "--ascii":
            for v in verts:
                out.write((" ".join(t for _, t in v) + " 1 0.5\n").encode())
            for f in faces:
                out.write((" ".join(str(i) for i in [len(f)] + f) + "\n").encode())
            return
        e = ">" if mode == "--big-endian" else "<"
        for v in verts:
            out.write(struct.pack(e + "5f", v[0][0], v[1][0], v[2][0], 1.0, 0.5))
        for f in faces:
            out.write(struct.pack(e + "B", len(f)) + struct.pack(e + f"{len(f)}i", *f))


main()
