#!/usr/bin/env bash
# Soak: renders N random valid scenes (default 1000) and checks that none panics, none has a NaN
# or infinite pixel, memory stays flat, and `illum render` exits 0 on each.
#
#   scripts/soak.sh [N] [FIRST_SEED]
#
# Step 1 runs the soak test of crates/cli/tests/soak.rs in a release build: N seeded scenes
# (random lights, materials, shapes, transforms, cameras, shading modes; one in ten ray traced,
# one in ten path traced) rendered in one process, every pixel checked, the resident set sampled
# after each scene (flat: it may not grow by 64 MiB after the first quarter). It writes each
# scene to $SOAK_DIR (default target/soak) as NNNN.toml with its backend's options in NNNN.args.
# Step 2 renders every one of them again through the release `illum` binary to EXR, checking
# the exit status and recording each run's peak resident set (/usr/bin/time), and prints the
# largest and the median. The exit status is 1 if anything failed.
set -euo pipefail

cd "$(dirname "$0")/.."
n=${1:-1000}
seed=${2:-1}
dir=${SOAK_DIR:-target/soak}
target=${CARGO_TARGET_DIR:-target}
rm -rf "$dir"
mkdir -p "$dir/out"
dir=$(cd "$dir" && pwd)

echo "soak: step 1, $n scenes in one process (release build)" >&2
start=$(date +%s)
ILLUM_SOAK_N=$n ILLUM_SOAK_SEED=$seed ILLUM_SOAK_DIR=$dir \
    cargo test --release -q -p illum --test soak -- --nocapture 2>&1 | grep -v '^$' >&2
echo "soak: step 1 took $(($(date +%s) - start)) s" >&2

echo "soak: step 2, the same scenes through the illum binary" >&2
cargo build --release -q -p illum >&2
illum=$target/release/illum
have_time=0
if [ -x /usr/bin/time ]; then have_time=1; fi
failed=0
rss_list=$dir/rss.txt
: >"$rss_list"
start=$(date +%s)
for scene in "$dir"/*.toml; do
    base=${scene%.toml}
    args=()
    read -r -a args <"$base.args" || true
    out=$dir/out/$(basename "$base").exr
    if [ $have_time -eq 1 ]; then
        if ! /usr/bin/time -f '%M' -o "$base.rss" "$illum" -q render "$scene" -o "$out" "${args[@]}" 2>"$base.err"; then
            echo "FAILED: $scene ${args[*]}: $(cat "$base.err")" >&2
            failed=$((failed + 1))
        fi
        cat "$base.rss" >>"$rss_list"
    elif ! "$illum" -q render "$scene" -o "$out" "${args[@]}" 2>"$base.err"; then
        echo "FAILED: $scene ${args[*]}: $(cat "$base.err")" >&2
        failed=$((failed + 1))
    fi
    rm -f "$out"
done
count=$(find "$dir" -name '*.toml' | wc -l)
echo "soak: step 2, $count runs in $(($(date +%s) - start)) s, $failed failed" >&2
if [ -s "$rss_list" ]; then
    sort -n "$rss_list" | awk '{v[NR] = $1} END {printf "soak: peak resident set per run: median %d KiB, largest %d KiB\n", v[int((NR + 1) / 2)], v[NR]}' >&2
fi
[ $failed -eq 0 ]
