#!/usr/bin/env bash
# The lab's frame rate in headless chromium (crates/lab/browser/bench.mjs): the level-5 sphere at
# 512×512 with two lights in Gouraud and Phong shading; fails under 30 frames/s. Numbers are in
# docs/performance.md. Builds illum (with the lab built in) first; `scripts/install-lab.sh`
# installs the rest.
set -euo pipefail
cd "$(dirname "$0")/.."
target_dir=${CARGO_TARGET_DIR:-$PWD/target}
cargo build -p illum --locked -q
ILLUM="$target_dir/debug/illum" node crates/lab/browser/bench.mjs "$@"
