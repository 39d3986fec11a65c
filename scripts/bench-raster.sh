#!/usr/bin/env bash
# The rasterizer benchmark of docs/performance.md: illum's rasterizer and Mesa's llvmpipe on the
# same scene (bench/README.md: the level-8 lecture sphere, 1920x1080, 1 and 8 distant lights),
# interleaved round by round (A B A B) in one run, medians and best rounds, and the ratios.
#
#   scripts/bench-raster.sh [--rounds N] [--frames N]
#
# Mesa runs off-screen (OSMesa, same gallium llvmpipe as the GLUT window; bench/README.md) with
# LP_NUM_THREADS = nproc; illum runs `cargo bench -p illum-bench --bench raster` on all cores.
# Prints a Markdown table (and the raw lines on stderr).
set -euo pipefail
cd "$(dirname "$0")/.."

rounds=3
frames=20
while [ $# -gt 0 ]; do
    case $1 in
        --rounds) rounds=${2:?}; shift ;;
        --frames) frames=${2:?}; shift ;;
        -h | --help) sed -n 2,10p "$0"; exit 0 ;;
        *) echo "bench-raster: unknown argument '$1'" >&2; exit 2 ;;
    esac
    shift
done

make -s -C bench/mesa sphere_bench_osmesa >&2
cargo bench -q -p illum-bench --bench raster --no-run >&2 2>/dev/null || cargo bench -p illum-bench --bench raster --no-run >&2
raw=$(mktemp)
trap 'rm -f "$raw"' EXIT
export LIBGL_ALWAYS_SOFTWARE=1 GALLIUM_DRIVER=llvmpipe LP_NUM_THREADS=$(nproc)
for r in $(seq 1 "$rounds"); do
    echo "bench-raster: round $r of $rounds (load $(cut -d' ' -f1-3 /proc/loadavg))" >&2
    for cfg in "--lights 1" "--lights 8" "--lights 1 --shade flat"; do
        # shellcheck disable=SC2086
        bench/mesa/sphere_bench_osmesa --path arrays $cfg --frames "$frames" --warmup 3 | grep '^mesa ' | tee -a "$raw" >&2
    done
    cargo bench -q -p illum-bench --bench raster -- --frames "$frames" --modes gouraud,flat,phong --lights 1,8 \
        | grep '^illum ' | tee -a "$raw" >&2
done

python3 - "$raw" <<'PY'
import statistics, sys
rows = {}
for line in open(sys.argv[1]):
    kv = dict(p.split("=", 1) for p in line.split()[1:] if "=" in p)
    if line.startswith("mesa "):
        key = ("mesa", "gouraud" if kv["shade"] == "smooth" else "flat", kv["lights"])
    else:
        key = ("illum", kv["mode"], kv["lights"])
    fps = float(kv["fps"]); frames = int(kv["frames"])
    cpu = float(kv["cpu_seconds"]) * 1000 / frames
    rows.setdefault(key, []).append((fps, cpu))
def stat(key):
    v = rows.get(key)
    if not v: return None
    return statistics.median(f for f, _ in v), max(f for f, _ in v), statistics.median(c for _, c in v)
print("| shading, lights | Mesa fps median / best | Mesa CPU ms/frame | illum fps median / best | illum CPU ms/frame | illum/Mesa, best fps | illum/Mesa, CPU per frame |")
print("|---|---:|---:|---:|---:|---:|---:|")
for mode, lights in [("gouraud","1"),("gouraud","8"),("flat","1"),("flat","8"),("phong","1"),("phong","8")]:
    m, i = stat(("mesa", mode, lights)), stat(("illum", mode, lights))
    if i is None: continue
    ms = f"{m[0]:.1f} / {m[1]:.1f}" if m else "–"
    mc = f"{m[2]:.0f}" if m else "–"
    r1 = f"{i[1]/m[1]:.2f}" if m else "–"
    r2 = f"{m[2]/i[2]:.2f}" if m else "–"
    label = {"gouraud": "Gouraud (GL_SMOOTH)", "flat": "flat (GL_FLAT)", "phong": "Phong (per pixel; GL has none)"}[mode]
    print(f"| {label}, {lights} | {ms} | {mc} | {i[0]:.1f} / {i[1]:.1f} | {i[2]:.0f} | {r1} | {r2} |")
PY
