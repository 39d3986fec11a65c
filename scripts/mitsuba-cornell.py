#!/usr/bin/env python3
"""Renders illum's Cornell box scene with Mitsuba 3, as the path tracer's reference.

The scene is the one illum renders, read from the same files: the camera from
crates/pathtrace/tests/data/cornell/cornell.toml, the triangles and materials from cornell.obj
and cornell.mtl beside it (written by scripts/cornell-box.py). Mitsuba gets one shape per
material (its OBJ loader takes one BSDF per file, so the triangles are regrouped into temporary
OBJ files), `diffuse` BSDFs with the MTL's Kd, an `area` emitter with the lamp's Ke, face
normals, a `perspective` sensor with the same vertical field of view, near and far planes, a
box reconstruction filter (each sample lands in its own pixel, as in illum) and the `path`
integrator with max_depth 65 (illum's 64 bounces plus the camera segment; --max-depth sets the
bounces) and Russian roulette from illum's default depth, 3 (--rr-depth; Mitsuba's own default
is 5). Both count depth the same way: the camera path's first surface interaction makes it 1,
and roulette plays once it is at least rr_depth, with the same survival probability (the
largest component of the throughput, at most 0.95).

--scene cornell-spheres renders cornell-spheres.toml instead: the same box and lamp with that
file's analytic spheres (`shape = "sphere"`, `translate`, a uniform `scale` as the radius) as
Mitsuba `sphere` shapes. Their materials map as follows, and any other material is an error:
a perfect mirror (k_d = k_s = 0, mirror = 1, no transmittance) to a `conductor` with
`material = none` (reflectance 1 at every angle); glass (k_d = k_s = mirror = 0,
transmittance = 1, fresnel = true) to a smooth `dielectric` with int_ior = ior (Mitsuba's
exact Fresnel against illum's Schlick approximation, within 0.01 in reflectance at ior 1.5).

Usage:
  pip install mitsuba          # 3.9; the llvm variants also need Debian's libllvm19
  scripts/mitsuba-cornell.py --size 32 --spp 65536 --rr-depth 5 --out crates/pathtrace/tests/data/cornell/mitsuba-32x32.exr
  scripts/mitsuba-cornell.py --scene cornell-spheres --size 32 --spp 65536 --rr-depth 5 --out crates/pathtrace/tests/data/cornell/mitsuba-spheres-32x32.exr
  scripts/mitsuba-cornell.py --variant llvm_ad_rgb --size 256 --spp 64 --time --repeat 3

--time prints one line per round, `variant=... size=... spp=... seconds=... samples_per_second=...`
(the time of mi.render alone, after a warm-up render that also compiles the llvm kernels), for
docs/performance.md. For llvm_ad_rgb, DRJIT_LIBLLVM_PATH must name libLLVM 19 (Debian's
libllvm19: /usr/lib/x86_64-linux-gnu/libLLVM.so.19.1); Dr.Jit crashes on Debian 12's LLVM 15.
"""

import argparse
import os
import sys
import tempfile
import time
import tomllib

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
SCENE_DIR = os.path.join(ROOT, "crates", "pathtrace", "tests", "data", "cornell")


def read_obj(path):
    """Vertices and, per material, the triangles (1-based indices) of a triangle-only OBJ."""
    vertices, groups, material = [], {}, None
    for line in open(path, encoding="utf-8"):
        words = line.split()
        if not words or words[0].startswith("#"):
            continue
        if words[0] == "v":
            vertices.append(tuple(float(x) for x in words[1:4]))
        elif words[0] == "usemtl":
            material = words[1]
        elif words[0] == "f":
            assert len(words) == 4, "cornell.obj holds triangles only"
            groups.setdefault(material, []).append(tuple(int(w.split("/")[0]) for w in words[1:]))
    return vertices, groups


def read_mtl(path):
    materials, name = {}, None
    for line in open(path, encoding="utf-8"):
        words = line.split()
        if not words or words[0].startswith("#"):
            continue
        if words[0] == "newmtl":
            name = words[1]
            materials[name] = {"Kd": (0.0, 0.0, 0.0), "Ke": (0.0, 0.0, 0.0)}
        elif words[0] in ("Kd", "Ke"):
            materials[name][words[0]] = tuple(float(x) for x in words[1:4])
    return materials


def sphere_bsdf(name, m):
    """The Mitsuba BSDF of illum material `m` (a table of cornell-spheres.toml) on a sphere."""
    def value(key, default):
        v = m.get(key, default)
        return tuple(float(x) for x in v) if isinstance(v, list) else (float(v),) * 3

    kd, ks, mirror, kt = value("k_d", 0.8), value("k_s", 0.0), value("mirror", 0.0), value("transmittance", 0.0)
    black = lambda c: max(c) == 0.0
    if black(kd) and black(ks) and black(kt) and mirror == (1.0, 1.0, 1.0) and not m.get("fresnel", False):
        return {"type": "conductor", "material": "none"}
    if black(kd) and black(ks) and black(mirror) and kt == (1.0, 1.0, 1.0) and m.get("fresnel", False):
        return {"type": "dielectric", "int_ior": float(m["ior"]), "ext_ior": 1.0}
    sys.exit(f"mitsuba-cornell.py: material {name!r} is neither a perfect mirror nor Fresnel glass: {m}")


def spheres(toml):
    """(centre, radius, material name) of every analytic sphere of an illum scene table."""
    out = []
    for o in toml.get("object", []):
        if o.get("shape") != "sphere":
            continue
        if not o.get("analytic", False) or "rotate" in o:
            sys.exit(f"mitsuba-cornell.py: sphere {o.get('name')!r} must be analytic and unrotated")
        scale = o.get("scale", 1.0)
        if isinstance(scale, list):
            sys.exit(f"mitsuba-cornell.py: sphere {o.get('name')!r} needs a uniform scale (its radius)")
        out.append((tuple(float(x) for x in o.get("translate", [0, 0, 0])), float(scale), o["material"]))
    return out


def scene_dict(mi, size, spp, seed, max_depth, rr_depth, scene_name="cornell"):
    toml = tomllib.load(open(os.path.join(SCENE_DIR, f"{scene_name}.toml"), "rb"))
    cam = toml["camera"]
    vertices, groups = read_obj(os.path.join(SCENE_DIR, "cornell.obj"))
    materials = read_mtl(os.path.join(SCENE_DIR, "cornell.mtl"))
    tmp = tempfile.mkdtemp(prefix="mitsuba-cornell-")
    scene = {
        "type": "scene",
        "integrator": {"type": "path", "max_depth": max_depth + 1, "rr_depth": rr_depth},
        "sensor": {
            "type": "perspective",
            "fov": float(cam["fov"]),
            "fov_axis": "y",
            "near_clip": float(cam["near"]),
            "far_clip": float(cam["far"]),
            "to_world": mi.ScalarTransform4f().look_at(origin=cam["eye"], target=cam["target"], up=cam["up"]),
            "sampler": {"type": "independent", "sample_count": spp, "seed": seed},
            "film": {
                "type": "hdrfilm",
                "width": size,
                "height": size,
                "rfilter": {"type": "box"},
                "pixel_format": "rgb",
                "component_format": "float32",
            },
        },
    }
    for name, triangles in groups.items():
        path = os.path.join(tmp, f"{name}.obj")
        with open(path, "w", encoding="utf-8") as f:
            for v in vertices:
                f.write("v %r %r %r\n" % v)
            for t in triangles:
                f.write("f %d %d %d\n" % t)
        m = materials[name]
        shape = {
            "type": "obj",
            "filename": path,
            "face_normals": True,
            "bsdf": {"type": "diffuse", "reflectance": {"type": "rgb", "value": list(m["Kd"])}},
        }
        if max(m["Ke"]) > 0:
            shape["emitter"] = {"type": "area", "radiance": {"type": "rgb", "value": list(m["Ke"])}}
        scene[f"shape_{name}"] = shape
    for i, (center, radius, material) in enumerate(spheres(toml)):
        scene[f"sphere_{i}"] = {
            "type": "sphere",
            "center": list(center),
            "radius": radius,
            "bsdf": sphere_bsdf(material, toml["material"][material]),
        }
    return scene


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--variant", default="scalar_rgb")
    ap.add_argument("--scene", default="cornell", choices=["cornell", "cornell-spheres"])
    ap.add_argument("--size", type=int, default=32)
    ap.add_argument("--spp", type=int, default=1024)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--max-depth", type=int, default=64, help="bounces, as illum counts them (Mitsuba's max_depth - 1)")
    ap.add_argument(
        "--rr-depth",
        type=int,
        default=3,
        help="bounces before Russian roulette, as both renderers count them (illum's default, 3; Mitsuba's own is 5)",
    )
    ap.add_argument("--out", help="EXR to write")
    ap.add_argument("--time", action="store_true", help="print the render time")
    ap.add_argument("--repeat", type=int, default=1)
    args = ap.parse_args()
    if args.rr_depth < 1:
        ap.error(f"--rr-depth must be at least 1 (Mitsuba's path integrator asks for it), not {args.rr_depth}")
    import mitsuba as mi

    mi.set_variant(args.variant)
    scene = mi.load_dict(scene_dict(mi, args.size, args.spp, args.seed, args.max_depth, args.rr_depth, args.scene))
    if args.time:
        # Warm-up: for the llvm variants with the same sample count, so that the timed rounds
        # reuse the compiled kernels (Dr.Jit caches them by their code, which holds the count).
        warm_spp = args.spp if args.variant.startswith("llvm") else 1
        mi.render(scene, spp=warm_spp, seed=args.seed)
    for _ in range(args.repeat):
        start = time.perf_counter()
        image = mi.render(scene, spp=args.spp, seed=args.seed)
        if hasattr(image, "numpy"):
            import drjit as dr

            dr.eval(image)
        seconds = time.perf_counter() - start
        if args.time:
            samples = args.size * args.size * args.spp
            print(
                f"variant={args.variant} size={args.size} spp={args.spp} seconds={seconds:.3f} "
                f"samples_per_second={samples / seconds:.0f}",
                flush=True,
            )
    if args.out:
        mi.Bitmap(image).write(args.out)
        print(f"mitsuba-cornell.py: wrote {args.out} ({args.size}x{args.size}, {args.spp} spp, {args.variant})", file=sys.stderr)


if __name__ == "__main__":
    main()
