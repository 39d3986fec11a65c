#!/usr/bin/env bash
# A/B timing of two builds of the Cornell-box path tracer bench, interleaved so that the
# machine's other load hits both alike (docs/performance.md, "Cornell box").
#
#   cp "$(cargo bench -p illum-pathtrace --bench cornell --no-run --message-format=json |
#         sed -n 's/.*"executable":"\([^"]*cornell[^"]*\)".*/\1/p' | tail -1)" /tmp/old   # before
#   ... change, rebuild, copy to /tmp/new ...
#   scripts/bench-ab.sh /tmp/old /tmp/new [ROUNDS] [-- bench arguments]
#
# Runs A then B ROUNDS times (default 5) with `--size 256 --spp 8 --threads 1 --repeat 1`
# unless bench arguments are given, and prints each one's samples/s, the medians and B/A.
set -euo pipefail
[ $# -ge 2 ] || { echo "usage: scripts/bench-ab.sh A B [ROUNDS] [-- ARGS...]" >&2; exit 2; }
a=$1 b=$2
shift 2
rounds=5
if [ $# -gt 0 ] && [ "$1" != "--" ]; then rounds=$1; shift; fi
[ $# -gt 0 ] && [ "$1" = "--" ] && shift
args=("$@")
[ ${#args[@]} -gt 0 ] || args=(--size 256 --spp 8 --threads 1 --repeat 1)
rate() { "$1" "${args[@]}" | sed -n 's/.*samples_per_second=\([0-9]*\).*/\1/p' | tail -1; }
ra=() rb=()
for _ in $(seq "$rounds"); do
    ra+=("$(rate "$a")")
    rb+=("$(rate "$b")")
done
median() { printf '%s\n' "$@" | sort -n | awk '{v[NR]=$1} END {print v[int((NR+1)/2)]}'; }
ma=$(median "${ra[@]}") mb=$(median "${rb[@]}")
echo "A: ${ra[*]} median $ma"
echo "B: ${rb[*]} median $mb"
awk -v a="$ma" -v b="$mb" 'BEGIN {printf "B/A %.3f\n", b / a}'
best() { printf '%s\n' "$@" | sort -n | tail -1; }
ba=$(best "${ra[@]}") bb=$(best "${rb[@]}")
awk -v a="$ba" -v b="$bb" 'BEGIN {printf "best A %d, best B %d, B/A %.3f\n", a, b, b / a}'
