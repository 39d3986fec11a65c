#!/usr/bin/env bash
# Runs bench/mesa/sphere_bench, one unmodified binary linked against Mesa, on Mesa's llvmpipe and
# on illum-gl (LD_LIBRARY_PATH pointing at illum's libGL.so.1, libGLU.so.1, libglut.so.3),
# alternating the two for every configuration, round after round, and prints a markdown table
# of medians, best rounds, CPU time per frame and the ratio illum / llvmpipe.
#
#   scripts/gl-bench.sh                 # 3 rounds, 20 frames (immediate mode: 7)
#   scripts/gl-bench.sh --rounds 5 --frames 30
#   scripts/gl-bench.sh --quick         # arrays with 1 light, 1 round, 5 frames
#   scripts/gl-bench.sh --paths fill,blend,bilinear,trilinear   # only the fill-bound rows
#   scripts/gl-bench.sh --baseline OLD/libillum_gl.so   # also time another build of illum-gl
#                                       # (e.g. main's), interleaved, as a third column
#
# Needs what scripts/install-mesa.sh installs; builds illum-gl in release mode and bench/mesa.
# Progress goes to stderr, the table to stdout.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
rounds=3 frames=20 warmup=2 quick=0 threads=$(nproc) paths= baseline=
while [ $# -gt 0 ]; do
    case $1 in
        --rounds) rounds=${2:?--rounds needs a number}; shift ;;
        --frames) frames=${2:?--frames needs a number}; shift ;;
        --warmup) warmup=${2:?--warmup needs a number}; shift ;;
        --threads) threads=${2:?--threads needs a number}; shift ;;
        --quick) quick=1 rounds=1 frames=5 ;;
        --paths) paths=${2:?--paths needs a list}; shift ;;
        --baseline) baseline=${2:?--baseline needs a library}; shift ;;
        -h | --help) sed -n '2,16p' "$0"; exit 0 ;;
        *) echo "gl-bench: unknown argument '$1'" >&2; exit 2 ;;
    esac
    shift
done

log() { echo "gl-bench: $*" >&2; }
die() { echo "gl-bench: error: $*" >&2; exit 1; }

command -v Xvfb >/dev/null || die "Xvfb missing (run scripts/install-mesa.sh)"
target=${CARGO_TARGET_DIR:-$root/target}
log "building illum-gl (release) and bench/mesa"
(cd "$root" && cargo build --release -p illum-gl >&2) || die "cargo build failed"
make -s -C "$root/bench/mesa" sphere_bench >&2 || die "building sphere_bench failed"
lib=$target/release/libillum_gl.so
[ -e "$lib" ] || die "no $lib after the build"
libdir=$target/release/illum-gl-lib
mkdir -p "$libdir"
for name in libGL.so.1 libGL.so libOpenGL.so.0 libGLU.so.1 libGLU.so libglut.so.3 libglut.so.3.12 libglut.so; do
    ln -sfn ../libillum_gl.so "$libdir/$name"
done
baselinedir=
if [ -n "$baseline" ]; then
    [ -f "$baseline" ] || die "no baseline library $baseline"
    baselinedir=$(mktemp -d)
    cp "$baseline" "$baselinedir/libillum_gl.so"
    for name in libGL.so.1 libGL.so libOpenGL.so.0 libGLU.so.1 libGLU.so libglut.so.3 libglut.so.3.12 libglut.so; do
        ln -sfn libillum_gl.so "$baselinedir/$name"
    done
fi

tmp=$(mktemp -d)
xvfb_pid=
cleanup() {
    [ -n "$xvfb_pid" ] && kill "$xvfb_pid" 2>/dev/null && wait "$xvfb_pid" 2>/dev/null
    rm -rf "$tmp"
    [ -n "$baselinedir" ] && rm -rf "$baselinedir"
    return 0
}
trap cleanup EXIT
Xvfb -displayfd 3 -noreset -screen 0 1920x1080x24 -nolisten tcp 3>"$tmp/display" 2>"$tmp/xvfb.log" &
xvfb_pid=$!
for _ in $(seq 100); do [ -s "$tmp/display" ] && break; sleep 0.1; done
[ -s "$tmp/display" ] || die "Xvfb did not start: $(cat "$tmp/xvfb.log")"
display=":$(tr -d '[:space:]' <"$tmp/display")"

program=$root/bench/mesa/sphere_bench
configs=("--path arrays --lights 1" "--path vbo --lights 1" "--path list --lights 1" "--path immediate --lights 1"
    "--path arrays --lights 8" "--path list --lights 8" "--path immediate --lights 8"
    "--path arrays --lights 1 --shade flat" "--path fill" "--path blend" "--path bilinear" "--path trilinear")
[ "$quick" = 1 ] && configs=("--path arrays --lights 1")
if [ -n "$paths" ]; then
    wanted=() IFS=, read -ra names <<<"$paths"
    for c in "${configs[@]}"; do
        for n in "${names[@]}"; do case "$c " in "--path $n "*) wanted+=("$c") ;; esac; done
    done
    [ ${#wanted[@]} -gt 0 ] || die "--paths $paths names no configuration"
    configs=("${wanted[@]}")
fi
whos="mesa illum"
[ -n "$baselinedir" ] && whos="mesa illum baseline"

# One run: prints "fps cpu_ms_per_frame" from the program's result line.
run_one() {
    local who=$1 n=$2
    shift 2
    local line
    if [ "$who" = mesa ]; then
        line=$(DISPLAY=$display LIBGL_ALWAYS_SOFTWARE=1 GALLIUM_DRIVER=llvmpipe LP_NUM_THREADS=$threads \
            "$program" "$@" --frames "$n" --warmup "$warmup" | grep '^mesa ')
        case $line in *renderer=llvmpipe*) ;; *) die "Mesa did not use llvmpipe: $line" ;; esac
    else
        local dir=$libdir
        [ "$who" = baseline ] && dir=$baselinedir
        line=$(LD_LIBRARY_PATH=$dir RAYON_NUM_THREADS=$threads "$program" "$@" --frames "$n" --warmup "$warmup" | grep '^mesa ')
        case $line in *renderer=illum-gl*) ;; *) die "the program did not load illum-gl: $line" ;; esac
    fi
    awk '{ for (i = 1; i <= NF; i++) { split($i, kv, "="); f[kv[1]] = kv[2] } printf "%s %.1f\n", f["fps"], 1000 * f["cpu_seconds"] / f["frames"] }' <<<"$line"
}

for r in $(seq "$rounds"); do
    log "round $r of $rounds"
    for c in "${!configs[@]}"; do
        n=$frames
        case ${configs[$c]} in *immediate*) n=$(( frames / 3 > 3 ? frames / 3 : 3 )) ;; esac
        for who in $whos; do
            # shellcheck disable=SC2086 # the configuration is several words on purpose
            read -r fps cpu < <(run_one "$who" "$n" ${configs[$c]})
            echo "$c $who $fps $cpu" >>"$tmp/results"
            log "  ${configs[$c]}: $who $fps fps, $cpu ms CPU/frame"
        done
    done
done

echo "illum-gl and Mesa llvmpipe (LP_NUM_THREADS=$threads) running bench/mesa/sphere_bench, 1920x1080; $rounds round(s), $frames frames; nproc $(nproc); load $(cut -d' ' -f1-3 /proc/loadavg)"
echo
if [ -n "$baselinedir" ]; then
    echo "| configuration | llvmpipe fps median / best | llvmpipe CPU ms/frame | illum fps median / best | illum CPU ms/frame | illum/llvmpipe, median fps | illum/llvmpipe, CPU per frame | baseline fps median | baseline CPU ms/frame | illum/baseline, CPU per frame |"
    echo "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
else
    echo "| configuration | llvmpipe fps median / best | llvmpipe CPU ms/frame | illum fps median / best | illum CPU ms/frame | illum/llvmpipe, median fps | illum/llvmpipe, CPU per frame |"
    echo "|---|---:|---:|---:|---:|---:|---:|"
fi
for c in "${!configs[@]}"; do
    awk -v c="$c" -v name="${configs[$c]}" -v base="${baselinedir:+1}" '
        function median(a, n,    i, j, t) {
            for (i = 2; i <= n; i++) for (j = i; j > 1 && a[j - 1] > a[j]; j--) { t = a[j]; a[j] = a[j - 1]; a[j - 1] = t }
            return n % 2 ? a[(n + 1) / 2] : (a[n / 2] + a[n / 2 + 1]) / 2
        }
        $1 == c { k = $2; n[k]++; fps[k, n[k]] = $3; cpu[k, n[k]] = $4; if ($3 > best[k]) best[k] = $3 }
        END {
            for (w = 0; w < 3; w++) {
                k = w == 0 ? "mesa" : w == 1 ? "illum" : "baseline"
                if (!n[k]) continue
                for (i = 1; i <= n[k]; i++) { f[i] = fps[k, i]; g[i] = cpu[k, i] }
                mf[k] = median(f, n[k]); mc[k] = median(g, n[k])
            }
            sub(/^--path /, "", name); gsub(/ --/, ", ", name); gsub(/lights /, "lights ", name)
            printf "| %s | %.2f / %.2f | %.0f | %.2f / %.2f | %.0f | %.2f | %.2f |", name, mf["mesa"], best["mesa"], mc["mesa"], mf["illum"], best["illum"], mc["illum"], mf["illum"] / mf["mesa"], mc["mesa"] / mc["illum"]
            if (base) printf " %.2f | %.0f | %.2f |", mf["baseline"], mc["baseline"], mc["baseline"] / mc["illum"]
            printf "\n"
        }' "$tmp/results"
done
