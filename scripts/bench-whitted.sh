#!/usr/bin/env bash
# The Whitted benchmark: illum's ray tracer and POV-Ray 3.7 on the same scene
# (scenes/16_whitted.toml and whitted.pov: checkerboard, mirror, glass and Phong spheres, a
# point light and a spotlight with shadows, depth 5, 640x480, one ray per pixel), interleaved
# round by round (A B C A B C) on the same thread count: POV-Ray with its analytic spheres
# (peer=povray), illum with its analytic spheres (peer=illum), POV-Ray with illum's
# 16,384-triangle spheres as mesh2 (peer=povray-mesh, written by bench/povray/mesh-spheres.py),
# illum on the same meshes (peer=illum-mesh, the bench's --meshes). Prints one line per run and
# the medians.
#
#   scripts/bench-whitted.sh [--rounds 5] [--threads 2]
#
# Needs Debian's povray (apt-get install povray). illum's side is
# `cargo bench -p illum-raytrace --bench whitted`, which reports load, BVH and trace times;
# POV-Ray's wall time is the whole process (parse, trace, PNG), its trace time what it prints.
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=5
threads=2
while [ $# -gt 0 ]; do
    case "$1" in
        --rounds) rounds=$2; shift 2 ;;
        --threads) threads=$2; shift 2 ;;
        *) echo "bench-whitted.sh: unknown option $1" >&2; exit 2 ;;
    esac
done
command -v povray >/dev/null || { echo "bench-whitted.sh: povray is not installed (apt-get install povray)" >&2; exit 2; }
cargo bench -p illum-raytrace --bench whitted --no-run >&2
bin=$(cargo bench -p illum-raytrace --bench whitted --no-run --message-format=json 2>/dev/null \
    | sed -n 's/.*"executable":"\([^"]*whitted[^"]*\)".*/\1/p' | tail -1)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
povray --version 2>&1 | head -1 >&2
python3 bench/povray/mesh-spheres.py "$tmp/whitted-mesh.pov"
pov=() pov_trace=() mesh=() mesh_trace=() ill=() ill_trace=() illm=() illm_trace=()
run_pov() { # scene name -> sets wall and trace (ms)
    local start end
    start=$(date +%s.%N)
    povray +I"$1" +O"$tmp/pov.png" +W640 +H480 -A +WT"$threads" -D +FN >"$tmp/pov.log" 2>&1
    end=$(date +%s.%N)
    wall=$(echo "($end - $start) * 1000" | bc -l)
    trace=$(sed -n 's/.*Trace Time:.*(\([0-9.]*\) seconds).*/\1/p' "$tmp/pov.log" | head -1)
    trace=$(echo "$trace * 1000" | bc -l)
    printf 'round=%d peer=%s threads=%d wall_ms=%.1f trace_ms=%.1f\n' "$r" "$2" "$threads" "$wall" "$trace"
}
for r in $(seq 1 "$rounds"); do
    run_pov bench/povray/whitted.pov povray
    pov+=("$wall") pov_trace+=("$trace")
    line=$("$bin" --threads "$threads" --repeat 1 --scene scenes/16_whitted.toml | tail -1)
    echo "round=$r peer=illum ${line#round=0 }"
    ill+=("$(echo "$line" | sed -n 's/.*total_ms=\([0-9.]*\).*/\1/p')")
    ill_trace+=("$(echo "$line" | sed -n 's/.*trace_ms=\([0-9.]*\).*/\1/p')")
    run_pov "$tmp/whitted-mesh.pov" povray-mesh
    mesh+=("$wall") mesh_trace+=("$trace")
    line=$("$bin" --threads "$threads" --repeat 1 --scene scenes/16_whitted.toml --meshes | tail -1)
    echo "round=$r peer=illum-mesh ${line#round=0 }"
    illm+=("$(echo "$line" | sed -n 's/.*total_ms=\([0-9.]*\).*/\1/p')")
    illm_trace+=("$(echo "$line" | sed -n 's/.*trace_ms=\([0-9.]*\).*/\1/p')")
done
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }
mp=$(median "${pov[@]}") mpt=$(median "${pov_trace[@]}") mi=$(median "${ill[@]}") mit=$(median "${ill_trace[@]}")
mm=$(median "${mesh[@]}") mmt=$(median "${mesh_trace[@]}") mim=$(median "${illm[@]}") mimt=$(median "${illm_trace[@]}")
printf 'median povray_wall_ms=%.1f povray_trace_ms=%.1f illum_total_ms=%.1f illum_trace_ms=%.1f povray_mesh_wall_ms=%.1f povray_mesh_trace_ms=%.1f illum_mesh_total_ms=%.1f illum_mesh_trace_ms=%.1f\n' \
    "$mp" "$mpt" "$mi" "$mit" "$mm" "$mmt" "$mim" "$mimt"
printf 'ratio (peer / illum, higher is better for illum) wall=%.2f trace=%.2f mesh_wall=%.2f mesh_trace=%.2f\n' \
    "$(echo "$mp / $mi" | bc -l)" "$(echo "$mpt / $mit" | bc -l)" "$(echo "$mm / $mim" | bc -l)" "$(echo "$mmt / $mimt" | bc -l)"
