#!/usr/bin/env bash
# The shading lab's browser suite (crates/lab/browser/lab.test.mjs): builds illum, whose build
# script compiles the lab to WebAssembly and embeds the page (crates/cli/build.rs), serves it with
# `illum lab`, and drives Debian's chromium through playwright-core. It checks that the wasm
# served is the one the build script built. A binary built without the lab (no wasm32 target), a
# missing browser or a failed test fails this script; nothing is skipped.
#
# The binary is the one `cargo test --workspace` builds for its CLI tests, built by that same
# command (the same packages and features), so that after it (scripts/test.sh) nothing is
# compiled again.
set -euo pipefail
cd "$(dirname "$0")/.."
target_dir=${CARGO_TARGET_DIR:-$PWD/target}
cargo test -q --workspace --locked --no-run
ILLUM="$target_dir/debug/illum" ILLUM_LAB_WASM="$target_dir/lab-wasm/wasm32-unknown-unknown/release/illum_lab.wasm" \
    node crates/lab/browser/lab.test.mjs
