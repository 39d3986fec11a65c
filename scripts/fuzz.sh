#!/usr/bin/env bash
# Runs every libFuzzer target of fuzz/ for SECONDS each (default 60), one after another, and
# prints a table of targets, seconds, executions and findings (docs/reliability.md reports runs).
#
#   scripts/fuzz.sh [SECONDS] [TARGET...]
#   scripts/fuzz.sh --ci              # what scripts/test.sh runs: see below
#
# --ci runs each target for a fixed number of inputs (about 15 s each on this 2-core machine)
# from a fixed seed, starting from the committed corpus and an empty working corpus: the same
# inputs on every run, so the test suite cannot fail by chance, while still fuzzing past the
# corpus on every CI run. Its working corpus is thrown away.
#
# Needs the nightly toolchain (for -Zsanitizer) and a C++ compiler (libfuzzer-sys builds
# libFuzzer). It builds the targets itself, with the flags `cargo fuzz build` uses by default
# (below), so cargo-fuzz need not be installed; the binaries are libFuzzer's usual command line.
# Each target starts from
# its committed seeds in fuzz/corpus/TARGET (read only) and a working corpus in
# $FUZZ_WORK/corpus/TARGET (default fuzz/target/work, kept between runs, not committed); what the
# fuzzer finds goes to fuzz/artifacts/TARGET. A finding is fixed where the bug is, with a
# regression test named for it, and the input is copied into fuzz/corpus/TARGET so that the
# stable test suite replays it (crates/scene/tests/regressions.rs, crates/cli/tests/fuzz_corpus.rs).
# The exit status is 1 if any target found a crash, a leak, a timeout or an out-of-memory input.
#
# Environment: CARGO_TARGET_DIR (where to build), FUZZ_WORK, FUZZ_RSS_MB (memory limit per input,
# default 2048), FUZZ_TIMEOUT (seconds per input, default 10), FUZZ_JOBS (parallel fuzzing
# processes per target, default 1).
set -euo pipefail

cd "$(dirname "$0")/.."
ci=0
if [ "${1:-}" = --ci ]; then
    ci=1
    shift
    set -- 0 "$@"
fi
seconds=${1:-60}
shift || true
targets=("$@")
# Inputs per target for --ci: about 15 s each at the rates of round 2 in docs/reliability.md.
declare -A ci_runs=([scene_toml]=70000 [scene_obj]=25000 [mtl]=70000 [newell]=400000 [png]=35000 [gl_calls]=70000
    [illumpart]=350000 [radiosity_solution]=100000 [scene_ply]=35000)
if [ ${#targets[@]} -eq 0 ]; then
    mapfile -t targets < <(sed -n 's/^name = "\(.*\)"$/\1/p' fuzz/Cargo.toml | grep -v '^illum-fuzz$')
fi
work=${FUZZ_WORK:-fuzz/target/work}
if [ $ci = 1 ]; then
    work=${CARGO_TARGET_DIR:-fuzz/target}/fuzz-ci-work
    rm -rf "$work"
    # One rayon worker: the coverage the fuzzer steers by then does not depend on scheduling.
    export RAYON_NUM_THREADS=1
fi
rss=${FUZZ_RSS_MB:-2048}
timeout=${FUZZ_TIMEOUT:-10}
jobs=${FUZZ_JOBS:-1}
parallel=()
if [ "$jobs" -gt 1 ]; then
    # libFuzzer's fork mode: each job logs to fuzz-JOB.log in the working directory.
    parallel=(-jobs="$jobs" -workers="$jobs")
fi
target_dir=${CARGO_TARGET_DIR:+$CARGO_TARGET_DIR/fuzz}
target_dir=$(realpath -m "${target_dir:-fuzz/target}")
host=$(rustc +nightly -vV | sed -n 's/^host: //p')

# The build `cargo fuzz build` makes by default: the release profile with debug assertions and
# overflow checks, SanitizerCoverage's inline 8-bit counters, PC table and comparison tracing
# for libFuzzer to steer by, AddressSanitizer, and `--cfg fuzzing`. An explicit --target keeps
# these flags off build scripts and proc macros. All targets at once.
export RUSTFLAGS="-Cpasses=sancov-module -Cllvm-args=-sanitizer-coverage-level=4 \
-Cllvm-args=-sanitizer-coverage-inline-8bit-counters -Cllvm-args=-sanitizer-coverage-pc-table \
-Cllvm-args=-sanitizer-coverage-trace-compares --cfg fuzzing -Zsanitizer=address \
-Cdebug-assertions -Coverflow-checks"
cargo +nightly build --manifest-path fuzz/Cargo.toml --release --locked --bins --target "$host" \
    --target-dir "$target_dir" >&2
unset RUSTFLAGS
bin_dir=$target_dir/$host/release
# ASan's defaults as cargo-fuzz runs them: libFuzzer reports leaks itself.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_odr_violation=0}

status=0
printf '%-18s %8s %12s %10s  %s\n' target seconds executions exec/s findings
for t in "${targets[@]}"; do
    mkdir -p "$work/corpus/$t" "fuzz/artifacts/$t" "fuzz/corpus/$t"
    log="$work/$t.log"
    before=$(find "fuzz/artifacts/$t" -type f | wc -l)
    set +e
    if [ $ci = 1 ]; then
        [ -n "${ci_runs[$t]:-}" ] || { echo "fuzz.sh: no --ci input count for target $t" >&2; exit 2; }
        budget=(-runs="${ci_runs[$t]}" -seed=1)
    else
        budget=(-max_total_time="$seconds")
    fi
    start=$SECONDS
    "$bin_dir/$t" -artifact_prefix="fuzz/artifacts/$t/" "$work/corpus/$t" "fuzz/corpus/$t" \
        "${budget[@]}" -rss_limit_mb="$rss" -timeout="$timeout" "${parallel[@]}" \
        -print_final_stats=1 >"$log" 2>&1
    rc=$?
    set -e
    if [ "$jobs" -gt 1 ]; then
        cat fuzz-*.log >>"$log" 2>/dev/null || true
        rm -f fuzz-*.log
    fi
    runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | awk '{s += $1} END {print s + 0}')
    after=$(find "fuzz/artifacts/$t" -type f | wc -l)
    found=$((after - before))
    if [ $rc -ne 0 ] || [ $found -ne 0 ]; then
        status=1
        what="$found new in fuzz/artifacts/$t (log: $log)"
    else
        what=none
    fi
    took=$((SECONDS - start))
    printf '%-18s %8s %12s %10s  %s\n' "$t" "$took" "$runs" "$((runs / (took > 0 ? took : 1)))" "$what"
done
exit $status
