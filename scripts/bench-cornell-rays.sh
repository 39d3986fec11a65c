#!/usr/bin/env bash
# Ray queries in the Cornell box: illum-accel against Embree 3 on the very same rays, one
# thread, interleaved round by round (docs/performance.md, "Ray casting"; the table in docs/performance-log.md).
#
#   scripts/bench-cornell-rays.sh [ROUNDS]
#
# The rays: crates/accel/benches/lanes.rs's five Cornell sets, written to files that
# bench/embree/embree_bench reads (`--write-rays`, `--rays`): `cornell` (origins uniform in the
# box, directions uniform), `cornell-bounce` (from the hit points of those, cosine-weighted about
# the normal: a diffuse bounce), `cornell-shadow` (from the same points to the lamp, t_max 1), and
# `cornell-pixel-bounce` / `cornell-pixel-shadow` (the same with the 16 rays of each packet from
# one point, as a pixel's samples leave their first hit when traced together).
# Each round runs illum's bench (one ray at a time and 16-ray packets) and Embree's (rtcIntersect1
# and rtcIntersect16, which Mitsuba 3's LLVM variants call) on each set. Prints every round and
# the medians of M rays/s with the ratios illum / Embree, packets to packets and single to
# single. Needs libembree-dev (apt) and a C compiler.
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=${1:-5}
bench/embree/build.sh
cargo bench -p illum-accel --bench lanes --no-run >&2
bin=$(cargo bench -p illum-accel --bench lanes --no-run --message-format=json 2>/dev/null |
    sed -n 's/.*"executable":"\([^"]*lanes[^"]*\)".*/\1/p' | tail -1)
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$bin" --only cornell-scalar-closest --write-rays "$dir" >/dev/null
obj=crates/pathtrace/tests/data/cornell/cornell.obj
sets=(cornell cornell-bounce cornell-shadow cornell-pixel-bounce cornell-pixel-shadow)
echo "machine: $(nproc) cores, $(sed -n 's/^model name\s*: //p' /proc/cpuinfo | head -n 1); load before: $(cut -d' ' -f1-3 /proc/loadavg)"
declare -A v
for r in $(seq "$rounds"); do
    # illum: all sets in one run ("<set> <kind> <rate> Mrays/s ...").
    while read -r set kind rate _; do
        v[$set,illum-$kind]+="$rate "
        echo "round=$r set=$set illum-$kind=$rate"
    done < <("$bin" --repeat 3 | grep '^cornell')
    for set in "${sets[@]}"; do
        for packet in 1 16; do
            line=$(bench/embree/embree_bench --obj "$obj" --rays "$dir/$set.rays" --threads 1 --repeat 3 \
                --width 64 --height 64 --packet "$packet")
            closest=$(echo "$line" | sed -n 's/.* random_mrays=\([0-9.]*\).*/\1/p')
            occluded=$(echo "$line" | sed -n 's/.* shadow_mrays=\([0-9.]*\).*/\1/p')
            name=$([ "$packet" = 1 ] && echo scalar || echo lanes)
            v[$set,embree-$name-closest]+="$closest "
            v[$set,embree-$name-occluded]+="$occluded "
            echo "round=$r set=$set embree-$name-closest=$closest embree-$name-occluded=$occluded"
        done
    done
done
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }
echo
echo "| rays | query | illum, one ray | Embree, rtcIntersect1 | ratio | illum, 16 lanes | Embree, 16 rays | ratio |"
echo "|---|---|---|---|---|---|---|---|"
for set in "${sets[@]}"; do
    for q in closest occluded; do
        # shellcheck disable=SC2086
        is=$(median ${v[$set,illum-scalar-$q]}) es=$(median ${v[$set,embree-scalar-$q]})
        # shellcheck disable=SC2086
        il=$(median ${v[$set,illum-lanes-$q]}) el=$(median ${v[$set,embree-lanes-$q]})
        awk -v s="$set" -v q="$q" -v is="$is" -v es="$es" -v il="$il" -v el="$el" \
            'BEGIN {printf "| %s | %s | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f |\n", s, q, is, es, is / es, il, el, il / el}'
    done
done
