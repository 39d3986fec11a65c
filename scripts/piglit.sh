#!/usr/bin/env bash
# Runs piglit's OpenGL 1.x tests on Mesa llvmpipe and on illum, under one Xvfb, and compares
# them. The tests: the "opengl" profile's `spec@!opengl 1.0` … `1.5` groups, and the groups of
# the extensions that GL 1.2-1.5 took into the core (GL 1.5 specification, appendices C-F:
# arb_texture_cube_map, ext_fog_coord, arb_vertex_buffer_object, ...; EXTENSION_GROUPS below).
#
#   scripts/piglit.sh [--update-docs] [--jobs N] [--only REGEX]
#
# Each test runs as piglit runs it (`BINARY ARGS -auto -fbo` in piglit's bin folder,
# PIGLIT_PLATFORM=glx) with a time limit of $PIGLIT_TIMEOUT seconds (default 30) and a memory
# cap of $PIGLIT_MEMORY_KB (ulimit -v, default 4 GiB: Mesa itself takes 23 GB on some abusive
# programs, issue 28). Tests piglit marks concurrent run $jobs at a time (default: the number
# of CPUs), the rest one after another. illum runs with LD_LIBRARY_PATH set to its library
# folder (links to the debug build of illum-gl), so piglit's util library and
# waffle load illum's libGL.so.1.
#
# It prints both pass counts and writes target/piglit/{mesa,illum}.tsv and
# target/piglit/differences.md (each test illum does not pass where llvmpipe does, with the
# reason illum's run printed). With --update-docs it replaces the section between the markers
# in docs/conformance.md. It fails when illum passes fewer tests than the floor committed in
# scripts/piglit-floor.txt (raise the floor when illum passes more: see docs/conformance.md).
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$(pwd)

update_docs=0
jobs=$(nproc)
only=''
while [ $# -gt 0 ]; do
    case $1 in
        --update-docs) update_docs=1 ;;
        --jobs) jobs=$2; shift ;;
        --only) only=$2; shift ;;
        *) echo "piglit.sh: unknown argument $1" >&2; exit 2 ;;
    esac
    shift
done

piglit=/usr/lib/x86_64-linux-gnu/piglit
for need in "$piglit/bin" "$piglit/tests/opengl.xml.gz"; do
    [ -e "$need" ] || { echo "piglit.sh: $need is missing: install the Debian package piglit (scripts/install-winsys.sh)" >&2; exit 1; }
done
command -v Xvfb >/dev/null || { echo "piglit.sh: Xvfb is missing (scripts/install-mesa.sh)" >&2; exit 1; }

out=$repo/target/piglit
rm -rf "$out"
mkdir -p "$out/logs/mesa" "$out/logs/illum"

# The test suite's own build (the same packages and features): nothing is compiled again after
# `cargo test --workspace` (scripts/test.sh).
cargo test -q --workspace --locked --no-run >&2
target=$(cargo metadata --format-version 1 --no-deps | python3 -c 'import json,sys; print(json.load(sys.stdin)["target_directory"])')
# The folder of illum's library under all its names (libGL.so.1, libEGL.so.1, ...).
libdir=$("$target/debug/illum" gl-libdir)

# The test list: name, whether it may run concurrently, and its command line.
python3 - "$piglit/tests/opengl.xml.gz" "$only" > "$out/tests.tsv" <<'EOF'
import ast, gzip, re, sys
import xml.etree.ElementTree as ET
# The extensions of GL 1.2-1.5's core (GL 1.5 specification, appendices C-F) that piglit's opengl
# profile has a group for.
EXTENSION_GROUPS = [
    'arb_texture_cube_map', 'arb_multisample', 'arb_texture_env_combine', 'ext_texture_env_combine',
    'arb_texture_env_crossbar', 'arb_texture_env_dot3', 'arb_texture_border_clamp',
    'arb_point_parameters', 'arb_depth_texture', 'arb_shadow', 'arb_window_pos', 'ext_fog_coord',
    'ext_secondary_color', 'ext_blend_color', 'ext_blend_minmax', 'ext_blend_subtract',
    'ext_blend_func_separate', 'arb_texture_mirrored_repeat', 'ext_texture_lod_bias',
    'ext_stencil_wrap', 'ext_multi_draw_arrays', 'sgis_generate_mipmap', 'arb_vertex_buffer_object',
    'arb_occlusion_query', 'ext_shadow_funcs',
]
group = re.compile(r'spec@(!opengl 1\.[0-5]|' + '|'.join(EXTENSION_GROUPS) + ')@')
root = ET.fromstring(gzip.open(sys.argv[1]).read())
only = re.compile(sys.argv[2]) if sys.argv[2] else None
for t in root:
    name = t.get('name')
    if not group.match(name) or (only and not only.search(name)):
        continue
    opts = {o.get('name'): o.get('value') for o in t}
    cmd = ast.literal_eval(opts['command'])
    concurrent = opts.get('run_concurrent', 'True') == 'True'
    print('\t'.join([name, '1' if concurrent else '0'] + [a for a in cmd if a != '']))
EOF
echo "piglit.sh: $(wc -l < "$out/tests.tsv") tests" >&2

xvfb_fd=$out/xvfb.display
Xvfb -displayfd 3 -noreset -screen 0 1024x768x24 -nolisten tcp 3>"$xvfb_fd" 2>/dev/null &
xvfb_pid=$!
trap 'kill $xvfb_pid 2>/dev/null || true' EXIT
for _ in $(seq 100); do [ -s "$xvfb_fd" ] && break; sleep 0.1; done
display=":$(head -1 "$xvfb_fd")"

# That the illum runs get illum: if the loader found Mesa instead (a missing library), every
# count would be Mesa's, silently.
vendor=$(DISPLAY=$display LD_LIBRARY_PATH=$libdir glxinfo -B 2>&1 | sed -n 's/^OpenGL vendor string: //p')
[ "$vendor" = illum ] || { echo "piglit.sh: with LD_LIBRARY_PATH=$libdir, glxinfo reports the vendor '$vendor', not illum" >&2; exit 1; }

# One test on one GL: writes "NAME<TAB>RESULT<TAB>REASON" to stdout.
run_one() {
    local gl=$1 line=$2
    local name concurrent cmd
    IFS=$'\t' read -r -a fields <<< "$line"
    name=${fields[0]}
    cmd=("${fields[@]:2}")
    local log="$out/logs/$gl/$(echo "$name" | tr -c 'A-Za-z0-9._-' '_').log"
    local status=0
    (
        cd "$piglit/bin"
        ulimit -v "${PIGLIT_MEMORY_KB:-4194304}"
        export DISPLAY=$display PIGLIT_PLATFORM=glx
        if [ "$gl" = illum ]; then
            export LD_LIBRARY_PATH=$libdir
        else
            export LIBGL_ALWAYS_SOFTWARE=1 GALLIUM_DRIVER=llvmpipe LP_NUM_THREADS=1
        fi
        exec timeout -k 5 "${PIGLIT_TIMEOUT:-30}" "./${cmd[0]}" "${cmd[@]:1}" -auto -fbo
    ) > "$log" 2>&1 < /dev/null || status=$?
    local result reason
    result=$(grep -o '"result": *"[a-z]*"' "$log" | tail -1 | sed 's/.*"\([a-z]*\)"$/\1/' || true)
    if [ "$status" = 124 ] || [ "$status" = 137 ]; then
        result=timeout
    elif [ -z "$result" ]; then
        result=crash
    fi
    # The reason: the first line that says what went wrong.
    reason=$(grep -v '^PIGLIT' "$log" | grep -m1 -i -E 'error|fail|probe|expected|unsupported|not supported|require|abort|segmentation|assert|no matching' | cut -c1-160 | tr '\t|' '  ' || true)
    [ -n "$reason" ] || reason="exit status $status"
    printf '%s\t%s\t%s\n' "$name" "$result" "$reason"
}
export -f run_one
export out display libdir piglit

for gl in mesa illum; do
    start=$(date +%s)
    { grep -P '\t1\t' "$out/tests.tsv" | tr '\n' '\0' | xargs -0 -P "$jobs" -I{} bash -c 'run_one "$0" "$1"' "$gl" {}
      grep -P '\t0\t' "$out/tests.tsv" | tr '\n' '\0' | xargs -0 -P 1 -I{} bash -c 'run_one "$0" "$1"' "$gl" {}
    } | sort > "$out/$gl.tsv"
    echo "piglit.sh: $gl: $(cut -f2 "$out/$gl.tsv" | sort | uniq -c | tr -s ' \n' ' ')($(( $(date +%s) - start )) s)" >&2
done

floor=$(grep -v '^#' scripts/piglit-floor.txt | head -1)
python3 - "$out" "$floor" "$update_docs" "$repo/docs/conformance.md" <<'EOF'
import sys, collections
out, floor, update, doc = sys.argv[1], int(sys.argv[2]), sys.argv[3] == '1', sys.argv[4]
def load(gl):
    r = {}
    for line in open(f'{out}/{gl}.tsv'):
        name, result, reason = (line.rstrip('\n').split('\t') + ['', ''])[:3]
        r[name] = (result, reason)
    return r
mesa, illum = load('mesa'), load('illum')
count = lambda r: collections.Counter(v[0] for v in r.values())
cm, ci = count(mesa), count(illum)
lines = []
groups = collections.Counter(n.split('@')[1] for n in mesa)
lines.append(f"piglit {len(mesa)} tests: `spec@!opengl 1.0` … `1.5` ({sum(v for k, v in groups.items() if k.startswith('!opengl'))}) "
             f"and {sum(v for k, v in groups.items() if not k.startswith('!opengl'))} of the core extensions' groups "
             f"(scripts/piglit.sh, Xvfb, `-auto -fbo`): "
             f"Mesa llvmpipe passes {cm['pass']}, illum passes {ci['pass']} (floor {floor}).")
lines.append('')
lines.append('| result | llvmpipe | illum |')
lines.append('|---|---|---|')
for k in ['pass', 'fail', 'skip', 'warn', 'crash', 'timeout']:
    lines.append(f"| {k} | {cm[k]} | {ci[k]} |")
lines.append('')
diff = [(n, mesa[n], illum.get(n, ('missing', ''))) for n in sorted(mesa) if mesa[n][0] == 'pass' and illum.get(n, ('',))[0] != 'pass']
extra = [n for n in sorted(illum) if illum[n][0] == 'pass' and mesa.get(n, ('',))[0] != 'pass']
lines.append(f"Tests llvmpipe passes and illum does not ({len(diff)}), with the reason illum's run gives:")
lines.append('')
lines.append('| test | illum | reason |')
lines.append('|---|---|---|')
for n, m, i in diff:
    lines.append(f"| {n.split('@', 2)[2]} ({n.split('@')[1].lstrip('!')}) | {i[0]} | {i[1].replace('|', ' ')} |")
lines.append('')
if extra:
    lines.append(f"Tests illum passes and llvmpipe does not: {', '.join(e.split('@', 2)[2] for e in extra)}.")
    lines.append('')
text = '\n'.join(lines)
open(f'{out}/differences.md', 'w').write(text)
print(text.split('\n')[0])
if update:
    begin, end = '<!-- piglit: begin (scripts/piglit.sh --update-docs) -->', '<!-- piglit: end -->'
    d = open(doc).read()
    if begin in d and end in d:
        d = d[:d.index(begin) + len(begin)] + '\n' + text + '\n' + d[d.index(end):]
    else:
        d += f"\n## piglit\n\n{begin}\n{text}\n{end}\n"
    open(doc, 'w').write(d)
if ci['pass'] < floor:
    print(f"piglit.sh: illum passes {ci['pass']} tests, fewer than the floor of {floor} (scripts/piglit-floor.txt)", file=sys.stderr)
    sys.exit(1)
EOF
