#!/usr/bin/env bash
# Times Mesa's software rasterizer (llvmpipe by default) on the lecture's sphere, level 8
# (262,144 triangles) at 1920x1080: every drawing path with 1 and 8 lights, GL_FLAT once, and
# the fill-bound scene (16 full-screen quads). Builds bench/mesa, starts its own Xvfb (stopped
# on exit) and prints a table, or JSON with --json, or the raw `mesa ...` lines with --raw.
#
#   scripts/bench-mesa.sh                  # the table (about 2-3 minutes on 2 cores)
#   scripts/bench-mesa.sh --json > m.json  # for a combined script
#   scripts/bench-mesa.sh --reference      # rewrite bench/mesa/reference/*.png
#
# Progress goes to stderr; only the result goes to stdout.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bench_dir=$root/bench/mesa

usage() {
    cat <<EOF
usage: scripts/bench-mesa.sh [--json | --raw | --reference] [options]
  --json               print one JSON object instead of the table
  --raw                print the program's own key=value lines
  --reference          only write the reference frames (level 5, 512x512) to bench/mesa/reference/
  --frames N           timed frames per run (default 30; immediate mode uses N/3, at least 5)
  --warmup N           untimed frames before each run (default 3)
  --repeat N           rounds over all configurations; the summary takes medians (default 3)
  --driver NAME        GALLIUM_DRIVER: llvmpipe (default) or softpipe
  --threads N          LP_NUM_THREADS (default: nproc = $(nproc))
  --backend glut|osmesa  window under Xvfb (default) or off-screen Mesa without X
  --quick              1 light, arrays path and fill only, 10 frames, 1 round (a smoke test)
EOF
}

mode=table frames=30 warmup=3 repeat=3 driver=llvmpipe threads=$(nproc) backend=glut quick=0
while [ $# -gt 0 ]; do
    case $1 in
        --json) mode=json ;;
        --raw) mode=raw ;;
        --reference) mode=reference ;;
        --frames) frames=${2:?--frames needs a number}; shift ;;
        --warmup) warmup=${2:?--warmup needs a number}; shift ;;
        --repeat) repeat=${2:?--repeat needs a number}; shift ;;
        --driver) driver=${2:?--driver needs a name}; shift ;;
        --threads) threads=${2:?--threads needs a number}; shift ;;
        --backend) backend=${2:?--backend needs glut or osmesa}; shift ;;
        --quick) quick=1 frames=10 repeat=1 ;;
        -h | --help) usage; exit 0 ;;
        *) echo "bench-mesa: unknown argument '$1'" >&2; usage >&2; exit 2 ;;
    esac
    shift
done
case $backend in glut | osmesa) ;; *) echo "bench-mesa: --backend must be glut or osmesa" >&2; exit 2 ;; esac
case $driver in llvmpipe | softpipe) ;; *) echo "bench-mesa: --driver must be llvmpipe or softpipe" >&2; exit 2 ;; esac

log() { echo "bench-mesa: $*" >&2; }
die() { echo "bench-mesa: error: $*" >&2; exit 1; }

# ---------------------------------------------------------------- prerequisites
missing=()
command -v gcc >/dev/null || missing+=(gcc)
command -v make >/dev/null || missing+=(make)
for h in GL/gl.h:libgl1-mesa-dev GL/glu.h:libglu1-mesa-dev GL/freeglut.h:freeglut3-dev GL/osmesa.h:libosmesa6-dev; do
    [ -e "/usr/include/${h%%:*}" ] || missing+=("${h#*:}")
done
compgen -G "/usr/lib/*/dri/swrast_dri.so" >/dev/null || missing+=(libgl1-mesa-dri)
if [ "$backend" = glut ]; then
    command -v Xvfb >/dev/null || missing+=(xvfb)
fi
if [ "$mode" = reference ]; then
    command -v python3 >/dev/null || missing+=(python3)
fi
if [ ${#missing[@]} -gt 0 ]; then
    die "missing packages: ${missing[*]} (run scripts/install-mesa.sh)"
fi

log "building $bench_dir"
make -s -C "$bench_dir" >&2 || die "build failed"

# ---------------------------------------------------------------- Xvfb
xvfb_pid=
cleanup() {
    if [ -n "$xvfb_pid" ] && kill -0 "$xvfb_pid" 2>/dev/null; then
        kill "$xvfb_pid" 2>/dev/null || true
        wait "$xvfb_pid" 2>/dev/null || true
    fi
    [ -n "${tmp:-}" ] && rm -rf "$tmp"
}
trap cleanup EXIT
trap 'exit 130' INT TERM
tmp=$(mktemp -d)

start_xvfb() {
    # -displayfd lets Xvfb pick a free display itself and report its number when it is ready.
    Xvfb -displayfd 3 -noreset -screen 0 1920x1080x24 -nolisten tcp 3>"$tmp/display" 2>"$tmp/xvfb.log" &
    xvfb_pid=$!
    for _ in $(seq 100); do
        if [ -s "$tmp/display" ]; then
            DISPLAY=":$(tr -d '[:space:]' <"$tmp/display")"
            export DISPLAY
            log "Xvfb pid $xvfb_pid on $DISPLAY"
            return 0
        fi
        kill -0 "$xvfb_pid" 2>/dev/null || break
        sleep 0.1
    done
    cat "$tmp/xvfb.log" >&2
    die "Xvfb did not start"
}

export LIBGL_ALWAYS_SOFTWARE=1 GALLIUM_DRIVER=$driver LP_NUM_THREADS=$threads
program=$bench_dir/sphere_bench
[ "$backend" = osmesa ] && program=$bench_dir/sphere_bench_osmesa

# Runs the program once; keeps its lines in $tmp/lines and checks it got the driver asked for.
run_one() {
    "$program" "$@" >"$tmp/one" || die "sphere_bench $* failed"
    local renderer
    renderer=$(sed -n 's/^mesa backend=[^ ]* renderer=\([^ ]*\) .*/\1/p' "$tmp/one")
    [ "$renderer" = "$driver" ] || die "GL_RENDERER is '$renderer', expected $driver (is LIBGL_ALWAYS_SOFTWARE honoured?)"
    cat "$tmp/one" >>"$tmp/lines"
    grep '^mesa ' "$tmp/one" | sed 's/^/bench-mesa: /' >&2
}

# ---------------------------------------------------------------- reference frames
if [ "$mode" = reference ]; then
    [ "$backend" = glut ] && start_xvfb
    out=$bench_dir/reference
    mkdir -p "$out"
    # llvmpipe's frames are the references; softpipe's get a suffix and show how far two
    # correct rasterizers of the same GL state differ.
    suffix=
    [ "$driver" = llvmpipe ] || suffix=-$driver
    for shade in smooth flat; do
        run_one --frames 0 --warmup 0 --level 5 --size 512x512 --lights 1 --shade "$shade" --out "$tmp/$shade.ppm"
        python3 "$bench_dir/ppm2png.py" "$tmp/$shade.ppm" "$out/sphere-level5-512-$shade$suffix.png"
        log "wrote $out/sphere-level5-512-$shade$suffix.png"
    done
    exit 0
fi

[ "$backend" = glut ] && start_xvfb

runs=()
if [ "$quick" = 1 ]; then
    runs+=("--path arrays --lights 1" "--path fill")
else
    for lights in 1 8; do
        for path in arrays vbo list immediate; do
            runs+=("--path $path --lights $lights")
        done
    done
    runs+=("--path arrays --lights 1 --shade flat" "--path arrays --lights 8 --shade flat" "--path fill")
fi
immediate_frames=$(( frames / 3 > 5 ? frames / 3 : 5 ))
# Repeats go round the whole list (A B C ... A B C ...), so that a burst of load from another
# process on this shared machine hits every configuration alike; the summary takes medians.
for rep in $(seq "$repeat"); do
    log "round $rep of $repeat"
    for r in "${runs[@]}"; do
        n=$frames
        case $r in *immediate*) n=$immediate_frames ;; esac
        # shellcheck disable=SC2086 # $r holds several words on purpose
        run_one $r --frames "$n" --warmup "$warmup"
    done
done

info=$(grep -m1 '^mesa-info ' "$tmp/lines")
gl_renderer=$(sed -n 's/.*gl_renderer="\([^"]*\)".*/\1/p' <<<"$info")
gl_version=$(sed -n 's/.*gl_version="\([^"]*\)".*/\1/p' <<<"$info")
load=$(cut -d' ' -f1-3 /proc/loadavg)

# One `summary` line per configuration, in first-run order: the median fps over the rounds,
# its range, the rate (triangles or fragments per second) at the median and at the best round
# (the least disturbed by other processes on a shared machine), and the median share
# of CPU the process got (cpu_seconds / seconds; llvmpipe runs vertex work on the calling
# thread and rasterizes on LP_NUM_THREADS threads, so it lies between 1 and threads + 1), and
# the median CPU milliseconds per frame: the work a frame costs, which other processes on a
# shared machine disturb far less than they disturb the wall time.
grep '^mesa ' "$tmp/lines" | awk '
    function sort(a, n,    i, j, t) {
        for (i = 2; i <= n; i++) for (j = i; j > 1 && a[j - 1] > a[j]; j--) { t = a[j]; a[j] = a[j - 1]; a[j - 1] = t }
    }
    function median(a, n) { sort(a, n); return n % 2 ? a[(n + 1) / 2] : (a[n / 2] + a[n / 2 + 1]) / 2 }
    {
        delete f
        for (i = 2; i <= NF; i++) f[substr($i, 1, index($i, "=") - 1)] = substr($i, index($i, "=") + 1)
        key = f["path"] == "fill" ? "path=fill quads=" f["quads"] : "path=" f["path"] " shade=" f["shade"] " lights=" f["lights"] " light_kind=" f["light_kind"] " level=" f["level"] " triangles=" f["triangles"]
        key = key " width=" f["width"] " height=" f["height"]
        if (!(key in count)) { order[++n_keys] = key; per_frame[key] = f["path"] == "fill" ? f["quads"] * f["width"] * f["height"] : f["triangles"] }
        c = ++count[key]
        fps[key, c] = f["fps"] + 0; share[key, c] = f["seconds"] > 0 ? f["cpu_seconds"] / f["seconds"] : 0
        cpu_ms[key, c] = f["frames"] > 0 ? 1000 * f["cpu_seconds"] / f["frames"] : 0
        frames[key] = f["frames"]
    }
    END {
        for (k = 1; k <= n_keys; k++) {
            key = order[k]; c = count[key]
            for (i = 1; i <= c; i++) { a[i] = fps[key, i]; b[i] = share[key, i]; d[i] = cpu_ms[key, i] }
            m = median(a, c); lo = a[1]; hi = a[c]; s = median(b, c); ms = median(d, c)
            rate = key ~ /path=fill/ ? "fragments_per_s" : "tris_per_s"
            printf "summary %s frames=%d runs=%d fps=%.2f fps_min=%.2f fps_max=%.2f cpu_share=%.2f cpu_ms_per_frame=%.1f %s=%.3e %s_best=%.3e\n", key, frames[key], c, m, lo, hi, s, ms, rate, m * per_frame[key], rate, hi * per_frame[key]
        }
    }' >"$tmp/summary"

case $mode in
raw)
    cat "$tmp/lines" "$tmp/summary"
    ;;
json)
    # One object; the numbers stay numbers. Keys are those of the program's result lines and of
    # the summary lines above.
    # shellcheck disable=SC2016 # an awk program: its $i are awk's fields
    to_json='
        {
            printf "%s{", (NR > 1 ? "," : "")
            for (i = 2; i <= NF; i++) {
                k = substr($i, 1, index($i, "=") - 1); v = substr($i, index($i, "=") + 1)
                if (v !~ /^-?[0-9.]+(e[-+]?[0-9]+)?$/) v = "\"" v "\""
                printf "%s\"%s\":%s", (i > 2 ? "," : ""), k, v
            }
            printf "}"
        }'
    printf '{"peer":"mesa","date":"%s","nproc":%s,"lp_num_threads":%s,"gl_renderer":"%s","gl_version":"%s","backend":"%s","loadavg":"%s","summary":[' \
        "$(date -u +%Y-%m-%dT%H:%M:%SZ)" "$(nproc)" "$threads" "$gl_renderer" "$gl_version" "$backend" "$load"
    awk "$to_json" "$tmp/summary"
    printf '],"runs":['
    grep '^mesa ' "$tmp/lines" | awk "$to_json"
    printf ']}\n'
    ;;
table)
    echo "Mesa $gl_renderer, $gl_version; backend $backend; LP_NUM_THREADS=$threads; nproc $(nproc); load $load"
    echo "fps: median and best of $repeat round(s); cpu: CPU seconds per wall second; cpu ms: CPU time per frame (medians); rates at the median and best fps"
    awk '
        BEGIN { printf "%-10s %-7s %-6s %6s %7s %7s %5s %7s %13s %13s\n", "path", "shade", "lights", "frames", "fps", "best", "cpu", "cpu ms", "per s", "best per s" }
        {
            delete f
            for (i = 2; i <= NF; i++) f[substr($i, 1, index($i, "=") - 1)] = substr($i, index($i, "=") + 1)
            if (f["path"] == "fill")
                printf "%-10s %-7s %-6s %6d %7.2f %7.2f %5.2f %7.1f %8.3g frag %8.3g frag\n", "fill", "-", "-", f["frames"], f["fps"], f["fps_max"], f["cpu_share"], f["cpu_ms_per_frame"], f["fragments_per_s"], f["fragments_per_s_best"]
            else
                printf "%-10s %-7s %-6s %6d %7.2f %7.2f %5.2f %7.1f %8.3g tris %8.3g tris\n", f["path"], f["shade"], f["lights"], f["frames"], f["fps"], f["fps_max"], f["cpu_share"], f["cpu_ms_per_frame"], f["tris_per_s"], f["tris_per_s_best"]
        }' "$tmp/summary"
    ;;
esac
