#!/usr/bin/env bash
# The Cornell box benchmark: illum's path tracer against Mitsuba 3 (scalar_rgb, and llvm_ad_rgb
# when Debian's libllvm19 is installed) on the same scene (crates/pathtrace/tests/data/cornell),
# the same size and the same samples per pixel, interleaved round by round. Prints one line per
# run, the medians of samples (camera paths) per second and the median of the rounds' own
# ratios (the renderers run back to back, in an order that alternates round by round).
#
#   scripts/bench-cornell.sh [--rounds 3] [--size 256] [--spp 16] [--threads 2] [--rr-depth 3] [--llvm-only]
#
# Both renderers get the same integrator settings: at most 64 bounces, Russian roulette from
# --rr-depth bounces (illum's default, 3; Mitsuba's own default of 5 makes its paths longer and
# its samples dearer, so it is always passed explicitly).
#
# Needs `pip install mitsuba` (3.9). Mitsuba uses every core; illum is given --threads (the
# machine's core count by default), so both use the same number.
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=3 size=256 spp=16 threads=$(nproc) rr_depth=3 scalar=1
while [ $# -gt 0 ]; do
    case "$1" in
        --rounds) rounds=$2; shift 2 ;;
        --size) size=$2; shift 2 ;;
        --spp) spp=$2; shift 2 ;;
        --threads) threads=$2; shift 2 ;;
        --rr-depth) rr_depth=$2; shift 2 ;;
        --llvm-only) scalar=0; shift ;;
        *) echo "bench-cornell.sh: unknown option $1" >&2; exit 2 ;;
    esac
done
python3 -c 'import mitsuba' 2>/dev/null || { echo "bench-cornell.sh: pip install mitsuba" >&2; exit 2; }
variants=()
[ "$scalar" = 1 ] && variants+=(scalar_rgb)
llvm=$(ls /usr/lib/x86_64-linux-gnu/libLLVM.so.19* 2>/dev/null | head -1 || true)
if [ -n "$llvm" ]; then
    export DRJIT_LIBLLVM_PATH=$llvm
    variants+=(llvm_ad_rgb)
else
    echo "bench-cornell.sh: no libLLVM 19 (apt-get install libllvm19): skipping llvm_ad_rgb" >&2
    [ "$scalar" = 1 ] || exit 2
fi
cargo bench -p illum-pathtrace --bench cornell --no-run >&2
bin=$(cargo bench -p illum-pathtrace --bench cornell --no-run --message-format=json 2>/dev/null \
    | sed -n 's/.*"executable":"\([^"]*cornell[^"]*\)".*/\1/p' | tail -1)
python3 -c 'import mitsuba; print("mitsuba", mitsuba.__version__)' >&2
declare -A rates ratios
run_illum() {
    # Two renders, the second timed: a warm-up as Mitsuba gets one (scripts/mitsuba-cornell.py).
    line=$("$bin" --size "$size" --spp "$spp" --threads "$threads" --rr-depth "$rr_depth" --repeat 2 | tail -1)
    echo "round=$r peer=illum ${line#round=1 }"
    illum_rate=$(echo "$line" | sed -n 's/.*samples_per_second=\([0-9]*\).*/\1/p')
    rates[illum]+="$illum_rate "
}
for r in $(seq 1 "$rounds"); do
    # The order alternates, so that a drift of the machine's speed within a round (it moves by
    # tens of percent within minutes here) favours neither renderer.
    if [ $((r % 2)) = 0 ]; then run_illum; fi
    declare -A round_rate=()
    for v in "${variants[@]}"; do
        line=$(python3 scripts/mitsuba-cornell.py --variant "$v" --size "$size" --spp "$spp" --rr-depth "$rr_depth" --time | tail -1)
        echo "round=$r peer=mitsuba $line"
        round_rate[$v]=$(echo "$line" | sed -n 's/.*samples_per_second=\([0-9]*\).*/\1/p')
        rates[$v]+="${round_rate[$v]} "
    done
    if [ $((r % 2)) = 1 ]; then run_illum; fi
    for v in "${variants[@]}"; do
        ratios[$v]+="$(echo "$illum_rate / ${round_rate[$v]}" | bc -l) "
    done
done
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR]=$1} END {printf "%.6f\n", (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }
mi=$(median ${rates[illum]})
for v in "${variants[@]}"; do
    mv=$(median ${rates[$v]})
    # Two summaries: the ratio of the medians, and the median of each round's own ratio (the
    # two renderers measured back to back, which a drift between rounds does not move).
    printf 'median mitsuba_%s_samples_per_second=%.0f illum_samples_per_second=%.0f ratio_illum_over_mitsuba=%.2f median_round_ratio=%.2f round_ratios=%s\n' \
        "$v" "$mv" "$mi" "$(echo "$mi / $mv" | bc -l)" "$(median ${ratios[$v]})" \
        "$(printf '%.2f,' ${ratios[$v]} | sed 's/,$//')"
done
