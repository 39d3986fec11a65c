#!/usr/bin/env bash
# The shading lab's browser suite (crates/lab/browser/lab.test.mjs): builds the lab's static
# files (scripts/build-lab.sh) and the illum binary, serves them with `illum lab`, and drives
# Debian's chromium through playwright-core. A failed wasm build, a missing browser or a failed
# test fails this script; nothing is skipped.
set -euo pipefail
cd "$(dirname "$0")/.."
target_dir=${CARGO_TARGET_DIR:-$PWD/target}
scripts/build-lab.sh "$target_dir/lab"
cargo build -p illum --locked
ILLUM="$target_dir/debug/illum" ILLUM_LAB_ROOT="$target_dir/lab" node crates/lab/browser/lab.test.mjs
