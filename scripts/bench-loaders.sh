#!/usr/bin/env bash
# Loader timings for the input shapes that were quadratic (issue 28, item 8; docs/performance.md,
# "Loaders"): `illum info` on generated OBJ files, ROUNDS runs each (default 5), median wall
# time, with the binary given (default the release build):
#
#   scripts/bench-loaders.sh [ROUNDS] [ILLUM]
#
# Inputs (written to target/bench-loaders): one concave face of 100,000 corners (a star), a
# 100,000-triangle fan around one vertex whose faces are all within the crease angle (gentle)
# and one whose faces spread beyond it (steep), 40,000 distinct `usemtl` names, and `mtllib`
# named 2,000 times over a library of 20,000 materials each defined twice.
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=${1:-5}
illum=${2:-}
if [ -z "$illum" ]; then
    cargo build --release --locked -p illum >&2
    illum=target/release/illum
fi
dir=target/bench-loaders
mkdir -p "$dir"
python3 - "$dir" <<'PY'
import math, sys
d = sys.argv[1]
n = 100_000
with open(f'{d}/concave.obj', 'w') as f:
    for i in range(n):
        a = 2 * math.pi * i / n
        r = 1.0 if i % 2 == 0 else 0.5
        f.write(f'v {r * math.cos(a):.9f} {r * math.sin(a):.9f} 0\n')
    f.write('f ' + ' '.join(str(i + 1) for i in range(n)) + '\n')
for name, wave in [('fan-gentle', 0.02), ('fan-steep', 0.1)]:
    with open(f'{d}/{name}.obj', 'w') as f:
        f.write('v 0 0 0\n')
        for i in range(n + 1):
            a = 2 * math.pi * i / (n + 1)
            f.write(f'v {math.cos(a):.9f} {math.sin(a):.9f} {wave * math.sin(7 * a):.6f}\n')
        for i in range(n):
            f.write(f'f 1 {i + 2} {i + 3}\n')
with open(f'{d}/usemtl.obj', 'w') as f:
    f.write('v 0 0 0\nv 1 0 0\nv 0 1 0\n')
    for i in range(40_000):
        f.write(f'usemtl m{i}\nf 1 2 3\n')
with open(f'{d}/lib.mtl', 'w') as f:
    for i in range(40_000):
        f.write(f'newmtl m{i % 20_000}\nKd 0.5 0.5 0.5\n')
with open(f'{d}/mtllib.obj', 'w') as f:
    f.write('mtllib lib.mtl\n' * 2000)
    f.write('v 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl m1\nf 1 2 3\n')
PY
printf '%-12s %10s\n' input 'median s'
for input in concave fan-gentle fan-steep usemtl mtllib; do
    times=()
    for _ in $(seq "$rounds"); do
        start=$(date +%s.%N)
        "$illum" info "$dir/$input.obj" > /dev/null 2>&1
        times+=("$(echo "$(date +%s.%N) - $start" | bc)")
    done
    printf '%-12s %10s\n' "$input" "$(printf '%s\n' "${times[@]}" | sort -n | sed -n "$(( (rounds + 1) / 2 ))p")"
done
