#!/usr/bin/env bash
# Runs illum-gl's C ABI under the sanitizers: every GL test program of crates/gl/tests/programs,
# compiled against illum's libGL/libGLU/libglut, under valgrind's memcheck (invalid reads and
# writes, uses of uninitialised memory, definite leaks, in the C program and in illum's Rust
# library alike), and again built with AddressSanitizer and UndefinedBehaviorSanitizer on the C
# side. The Rust side's own ASan runs are the fuzz targets (scripts/fuzz.sh builds with it).
#
#   scripts/sanitize.sh [PROGRAM.c...]
#
# Needs valgrind, a C compiler and the GL/GLU/GLUT headers (apt: valgrind gcc libgl1-mesa-dev
# libglu1-mesa-dev freeglut3-dev). Frames are drawn at 64 x 64 (ILLUM_SIZE) to keep valgrind's
# 20-50x slowdown short. Prints one line per program and run; the exit status is 1 if any run
# reported an error.
set -euo pipefail

cd "$(dirname "$0")/.."
target=${CARGO_TARGET_DIR:-target}
programs=crates/gl/tests/programs
if [ $# -gt 0 ]; then
    sources=("$@")
else
    mapfile -t sources < <(ls "$programs"/*.c)
fi
for tool in valgrind cc; do
    command -v "$tool" >/dev/null || { echo "sanitize.sh: $tool is not installed" >&2; exit 2; }
done

# The debug build: line numbers in valgrind's reports, debug assertions on. Built by the test
# suite's own command (the same packages and features), so that after `cargo test --workspace`
# (scripts/test.sh) nothing is compiled again.
cargo test -q --workspace --locked --no-run >&2
libs=$("$target/debug/illum" gl-libdir)
work=$target/sanitize
rm -rf "$work"
mkdir -p "$work"

status=0
printf '%-28s %-10s %s\n' program run result
for src in "${sources[@]}"; do
    name=$(basename "$src" .c)
    for run in valgrind asan; do
        bin=$work/$name-$run
        flags=(-g -O1 -I "$programs")
        if [ $run = asan ]; then
            flags+=(-fsanitize=address,undefined -fno-omit-frame-pointer)
        fi
        if ! cc "${flags[@]}" "$src" -o "$bin" -L "$libs" -Wl,-rpath,"$libs" -lglut -lGLU -lGL -lm \
            2>"$bin.cc.log"; then
            printf '%-28s %-10s %s\n' "$name" $run "does not compile: $bin.cc.log"
            status=1
            continue
        fi
        log=$bin.log
        set +e
        if [ $run = valgrind ]; then
            ILLUM_SIZE=64x64 ILLUM_OUTPUT=$bin.png valgrind -q --error-exitcode=99 --leak-check=full \
                --errors-for-leak-kinds=definite --show-leak-kinds=definite "$bin" >"$log" 2>&1
        else
            # The Rust library is not instrumented: no leak check across it (LSan would report
            # what the C program's statics and the GL context keep until exit).
            ILLUM_SIZE=64x64 ILLUM_OUTPUT=$bin.png ASAN_OPTIONS=detect_leaks=0:abort_on_error=0 \
                UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 "$bin" >"$log" 2>&1
        fi
        rc=$?
        set -e
        if [ $rc -eq 0 ]; then
            result=clean
        elif [ $rc -eq 99 ] || grep -q 'ERROR: AddressSanitizer\|runtime error:' "$log"; then
            result="ERRORS: $log"
            status=1
        else
            # The program's own exit status (a conformance program that reports a failed check).
            result="exit $rc, no sanitizer error: $log"
        fi
        printf '%-28s %-10s %s\n' "$name" $run "$result"
    done
done
exit $status
