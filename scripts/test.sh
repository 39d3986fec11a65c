#!/usr/bin/env bash
# Runs illum's whole test suite on a fresh Debian 12 machine with a Rust toolchain: installs what
# the tests need (Mesa's software OpenGL, GLU, freeglut, Xvfb and a C compiler, for the GL
# conformance tests against llvmpipe; Slurm and munge, for the render-farm test
# crates/cli/tests/slurm.rs), then `cargo test --workspace`.
set -euo pipefail
cd "$(dirname "$0")/.."

if [ "$(id -u)" = 0 ]; then
    scripts/install-mesa.sh
    scripts/install-slurm.sh
else
    echo "test.sh: not root; assuming Mesa, freeglut, Xvfb, gcc, slurm-wlm and munge are installed" >&2
fi

cargo test --workspace --locked "$@"
