#!/usr/bin/env python3
"""Writes scenes/16_checker.obj and 16_checker.mtl: the Whitted scene's floor, 8 x 8 squares of 1.5 units
over -6 <= x, z <= 6 in y = 0, facing +y, alternating `light` and `dark` (POV-Ray's
`checker` pigment with the same size and phase: the square at the origin's +x, +z side is light)."""

import os

HERE = os.path.dirname(os.path.abspath(__file__))
lines = ["# The Whitted benchmark's checkerboard floor, written by bench/povray/checker.py.", "mtllib 16_checker.mtl"]
n = 0
for material in ("light", "dark"):
    lines.append(f"o {material}")
    lines.append(f"usemtl {material}")
    for i in range(8):
        for j in range(8):
            if ((i + j) % 2 == 0) != (material == "light"):
                continue
            x0, z0 = -6 + 1.5 * i, -6 + 1.5 * j
            x1, z1 = x0 + 1.5, z0 + 1.5
            for x, z in ((x0, z1), (x1, z1), (x1, z0), (x0, z0)):
                lines.append(f"v {x:g} 0 {z:g}")
            lines.append(f"f {n + 1} {n + 2} {n + 3} {n + 4}")
            n += 4
SCENES = os.path.join(HERE, "..", "..", "scenes")
open(os.path.join(SCENES, "16_checker.obj"), "w").write("\n".join(lines) + "\n")
open(os.path.join(SCENES, "16_checker.mtl"), "w").write(
    "# The checkerboard's squares, by bench/povray/checker.py: Lambertian, Ka = Kd.\n"
    "newmtl light\nKa 0.8 0.8 0.8\nKd 0.8 0.8 0.8\nKs 0 0 0\nillum 1\n\n"
    "newmtl dark\nKa 0.1 0.1 0.1\nKd 0.1 0.1 0.1\nKs 0 0 0\nillum 1\n"
)
