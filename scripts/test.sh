#!/usr/bin/env bash
# Runs illum's whole test suite on a fresh Debian 12 machine with a Rust toolchain: installs what
# the tests need (Mesa's software OpenGL, GLU, freeglut, Xvfb and a C compiler, for the GL
# conformance tests against llvmpipe; the wasm32 target, wasm-bindgen-cli, chromium and
# playwright-core for the lab), then `cargo test --workspace` and the lab's browser suite
# (scripts/test-lab.sh), which fails loudly if the wasm build or the browser is missing.
set -euo pipefail
cd "$(dirname "$0")/.."

if [ "$(id -u)" = 0 ]; then
    scripts/install-mesa.sh
else
    echo "test.sh: not root; assuming Mesa, freeglut, Xvfb and gcc are installed" >&2
fi
# Not root: it installs what it may (the wasm target, wasm-bindgen, playwright-core) and fails
# on a missing chromium.
scripts/install-lab.sh

cargo test --workspace --locked "$@"
scripts/test-lab.sh
