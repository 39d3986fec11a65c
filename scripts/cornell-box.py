#!/usr/bin/env python3
"""Writes the Cornell box that illum and Mitsuba 3 both render, from Cornell's measured data.

Reads assets/cornell-box/cornell-box-measured.txt (geometry, camera, the lamp's emission
spectrum and the three walls' reflectance spectra) and writes, into
crates/pathtrace/tests/data/cornell/:

  cornell.obj   every quad as two triangles (so that no loader chooses its own diagonal: the
                left wall is non-planar by 3.2 mm), one `o` per quad, faces wound so that walls
                face into the room, blocks face out and the lamp faces down
  cornell.mtl   white, red, green (Kd) and the lamp (Ke), `illum 1`: Lambertian only
  cornell.toml  illum's scene: the measured camera, no point lights, black background

Spectra become linear sRGB: each spectrum is integrated against the CIE 1931 colour-matching
functions (the multi-lobe Gaussian fit of Wyman, Sloan and Shirley 2013, "Simple Analytic
Approximations to the CIE XYZ Color Matching Functions", JCGT 2(2)) over 400-700 nm, the range
of the data, converted to linear sRGB by the IEC 61966-2-1 matrix, and divided channel by
channel by the result for a spectrum equal to 1, so that a perfect white reflector is
(1, 1, 1) (a von Kries white balance to the equal-energy illuminant). The lamp's spectrum is
the data's relative radiance, piecewise linear, taken as radiance in the same units.

The lamp is lowered from the ceiling's 548.8 to 548.0, as the measured file's notes and the
Embree/tinyobjloader OBJ do, so that it is not coplanar with the ceiling.

Usage: scripts/cornell-box.py [--check]   (--check: fail if the files on disk differ)
"""

import math
import os
import sys

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
MEASURED = os.path.join(ROOT, "assets", "cornell-box", "cornell-box-measured.txt")
OUT = os.path.join(ROOT, "crates", "pathtrace", "tests", "data", "cornell")
LAMP_Y = 548.0


def parse(path):
    sections, name = {}, None
    for raw in open(path, encoding="utf-8"):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        if line.startswith("["):
            name = line
            sections[name] = []
        else:
            words = line.split()
            try:
                sections[name].append([float(x) for x in words])
            except ValueError:  # a keyed line: "position 278.0 273.0 -800.0"
                sections[name].append([words[0]] + [float(x) for x in words[1:]])
    return sections


def lobe(lam, mu, s1, s2):
    s = s1 if lam < mu else s2
    return math.exp(-0.5 * ((lam - mu) / s) ** 2)


def cmf(lam):
    x = 1.056 * lobe(lam, 599.8, 37.9, 31.0) + 0.362 * lobe(lam, 442.0, 16.0, 26.7) - 0.065 * lobe(lam, 501.1, 20.4, 26.2)
    y = 0.821 * lobe(lam, 568.8, 46.9, 40.5) + 0.286 * lobe(lam, 530.9, 16.3, 31.1)
    z = 1.217 * lobe(lam, 437.0, 11.8, 36.0) + 0.681 * lobe(lam, 459.0, 26.0, 13.8)
    return x, y, z


def interp(table, lam):
    """Piecewise-linear value of [(wavelength, value)] at lam (clamped to the ends)."""
    if lam <= table[0][0]:
        return table[0][1]
    for (l0, v0), (l1, v1) in zip(table, table[1:]):
        if lam <= l1:
            return v0 + (v1 - v0) * (lam - l0) / (l1 - l0)
    return table[-1][1]


def raw_rgb(spectrum):
    """Linear sRGB of a spectrum, unnormalised: M · ∫ S(λ) (x̄, ȳ, z̄) dλ at 1 nm, 400-700 nm."""
    X = Y = Z = 0.0
    for lam in range(400, 701):
        w = 0.5 if lam in (400, 700) else 1.0  # trapezoid rule
        s = spectrum(lam)
        x, y, z = cmf(lam)
        X, Y, Z = X + w * s * x, Y + w * s * y, Z + w * s * z
    return (
        3.2406 * X - 1.5372 * Y - 0.4986 * Z,
        -0.9689 * X + 1.8758 * Y + 0.0415 * Z,
        0.0557 * X - 0.2040 * Y + 1.0570 * Z,
    )


def rgb(spectrum):
    white = raw_rgb(lambda lam: 1.0)
    return tuple(c / w for c, w in zip(raw_rgb(spectrum), white))


def fmt(v):
    return f"{v:.6g}"


def build():
    data = parse(MEASURED)
    refl = data["[reflectance] columns: wavelength_nm white green red (diffuse reflectance, 0..1)"]
    materials = {}
    for col, name in ((1, "white"), (2, "green"), (3, "red")):
        table = [(row[0], row[col]) for row in refl]
        materials[name] = tuple(min(max(c, 0.0), 1.0) for c in rgb(lambda lam, t=table: interp(t, lam)))
    lamp_table = [tuple(r) for r in data["[light_emission] columns: wavelength_nm relative_radiance (piecewise linear)"]]
    lamp = tuple(max(c, 0.0) for c in rgb(lambda lam: interp(lamp_table, lam)))

    quads = []
    for key, rows in data.items():
        if key.startswith("[quad "):
            # "[quad short_block.0] material=white"
            head, attrs = key[1:].split("]", 1)
            material = attrs.strip().split("=", 1)[1]
            quads.append((head.split()[1], material, [tuple(r) for r in rows]))

    def centre(points):
        return tuple(sum(p[i] for p in points) / len(points) for i in range(3))

    def sub(a, b):
        return tuple(x - y for x, y in zip(a, b))

    def dot(a, b):
        return sum(x * y for x, y in zip(a, b))

    def cross(a, b):
        return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])

    room = (278.0, 274.4, 279.6)
    blocks = {}
    for name, _, pts in quads:
        if "block" in name:
            blocks.setdefault(name.split(".")[0], []).extend(pts)
    obj = ["# The Cornell box from Cornell's measured data, written by scripts/cornell-box.py.",
           "# Units mm, y up; walls face into the room, blocks face out, the lamp faces down.",
           "mtllib cornell.mtl"]
    n_vertices = 0
    for name, material, pts in quads:
        if name == "light":
            pts = [(x, LAMP_Y, z) for x, _, z in pts]
            material = "light"
            want = (0.0, -1.0, 0.0)
        elif "block" in name:
            want = sub(centre(pts), centre(blocks[name.split(".")[0]]))
        else:
            want = sub(room, centre(pts))
        n = cross(sub(pts[1], pts[0]), sub(pts[2], pts[0]))
        if dot(n, want) < 0:
            pts = list(reversed(pts))
        obj.append(f"o {name}")
        obj.append(f"usemtl {material}")
        for p in pts:
            obj.append("v " + " ".join(fmt(c) for c in p))
        b = n_vertices
        obj.append(f"f {b + 1} {b + 2} {b + 3}")
        obj.append(f"f {b + 1} {b + 3} {b + 4}")
        n_vertices += 4
    mtl = ["# Measured reflectances and the lamp's radiance in linear sRGB, by scripts/cornell-box.py."]
    for name in ("white", "red", "green"):
        r, g, b = materials[name]
        mtl += [f"newmtl {name}", "Ka 0 0 0", f"Kd {fmt(r)} {fmt(g)} {fmt(b)}", "Ks 0 0 0", "illum 1", ""]
    r, g, b = lamp
    mtl += ["newmtl light", "Ka 0 0 0", "Kd 0 0 0", "Ks 0 0 0", f"Ke {fmt(r)} {fmt(g)} {fmt(b)}", "illum 1", ""]
    cam = {row[0]: row[1:] for row in data["[camera]"]}
    eye = cam["position"]
    assert cam["direction"] == [0.0, 0.0, 1.0] and cam["up"] == [0.0, 1.0, 0.0], cam
    fov = 2.0 * math.degrees(math.atan(0.5 * cam["film_height_m"][0] / cam["focal_length_m"][0]))
    toml = f"""# The Cornell box (Cornell University Program of Computer Graphics, measured data), with its lamp
# as a true area emitter: written by scripts/cornell-box.py; rendered by Mitsuba 3 for reference
# by scripts/mitsuba-cornell.py. No point lights and no ambient light: only the lamp lights it.

[camera]
eye = [{fmt(eye[0])}, {fmt(eye[1])}, {fmt(eye[2])}]
target = [{fmt(eye[0])}, {fmt(eye[1])}, 0]
up = [0, 1, 0]
fov = {fov:.4f}  # 2 atan(12.5 / 35): the 35 mm lens on 25 mm film
near = 10
far = 3000

[lighting]
ambient = 0

[[object]]
shape = "mesh"
file = "cornell.obj"

[render]
width = 32
height = 32
shading = "phong"
background = 0
"""
    return {
        "cornell.obj": "\n".join(obj) + "\n",
        "cornell.mtl": "\n".join(mtl),
        "cornell.toml": toml,
    }


def main():
    check = "--check" in sys.argv[1:]
    files = build()
    os.makedirs(OUT, exist_ok=True)
    stale = []
    for name, text in files.items():
        path = os.path.join(OUT, name)
        old = open(path, encoding="utf-8").read() if os.path.exists(path) else None
        if old != text:
            stale.append(name)
            if not check:
                with open(path, "w", encoding="utf-8") as f:
                    f.write(text)
    if check and stale:
        sys.exit(f"cornell-box.py: out of date: {', '.join(stale)}")
    print(f"cornell-box.py: {'checked' if check else 'wrote'} {len(files)} files in {os.path.relpath(OUT, ROOT)}")


if __name__ == "__main__":
    main()
