#!/usr/bin/env bash
# Runs illum's whole test suite on a fresh Debian 12 machine with a Rust toolchain: installs what
# the tests need (Mesa's software OpenGL, GLU, freeglut, Xvfb and a C compiler, for the GL
# conformance tests against llvmpipe; glxgears, glxinfo, xwd, the GLX/EGL headers and piglit for
# the window-system tests and the piglit comparison; Slurm and munge, for the render-farm test
# crates/cli/tests/slurm.rs; valgrind and the nightly toolchain, for the hardening steps; the
# wasm32 target, chromium and playwright-core for the lab), then `cargo test --workspace`, the
# SIMD identity tests again in the release profile, the lab's browser suite
# (scripts/test-lab.sh, which fails loudly if the wasm build or the browser is missing), piglit's
# GL 1.x tests on llvmpipe and on illum (scripts/piglit.sh: fewer passes than
# scripts/piglit-floor.txt fail), then the
# hardening steps of docs/reliability.md: every GL conformance program under valgrind and
# ASan/UBSan (scripts/sanitize.sh), and every fuzz target for a fixed number of inputs under ASan
# (scripts/fuzz.sh --ci). Each step prints how long it took, and the end a table of them.
#
# Every tool comes from a package (Debian's, npm's) or rustup; nothing is compiled from source
# but illum itself, once per profile: the debug build serves the tests, the lab's browser suite
# and the sanitizers alike.
set -euo pipefail
cd "$(dirname "$0")/.."

times=()
step() {
    local name=$1 start=$SECONDS
    shift
    echo "test.sh: $name" >&2
    "$@"
    times+=("$(printf '%6d s  %s' $((SECONDS - start)) "$name")")
    echo "test.sh: $name: $((SECONDS - start)) s" >&2
}

if [ "$(id -u)" = 0 ]; then
    step "install Mesa, freeglut, Xvfb, gcc" scripts/install-mesa.sh
    step "install glxgears, glxinfo, xwd, the GLX/EGL headers and piglit" scripts/install-winsys.sh
    step "install Slurm and munge" scripts/install-slurm.sh
    step "install valgrind and the nightly toolchain" scripts/install-hardening.sh
else
    echo "test.sh: not root; assuming Mesa, freeglut, Xvfb, gcc, mesa-utils, x11-apps, piglit, slurm-wlm, munge, valgrind and the nightly toolchain are installed" >&2
fi
# Before the first build: the `illum` binary's build script compiles the lab for wasm32. Not
# root: it installs what it may (the wasm target, playwright-core) and fails on a missing chromium.
step "install the wasm32 target, chromium, playwright-core" scripts/install-lab.sh

step "cargo test --workspace" cargo test --workspace --locked "$@"
# The SIMD lane code must give the same bits at every width (AVX-512, AVX2, baseline) as the
# optimiser compiles it for a release: its identity tests again, in the release profile.
step "the SIMD identity tests in the release profile" \
    cargo test --release --locked -p illum-accel -p illum-pathtrace --lib -- every_instruction_set every_simd_width
step "the lab in chromium (scripts/test-lab.sh)" scripts/test-lab.sh
step "piglit's GL 1.x tests on llvmpipe and illum (scripts/piglit.sh)" scripts/piglit.sh
step "the GL conformance programs under valgrind and ASan/UBSan (scripts/sanitize.sh)" scripts/sanitize.sh
step "the fuzz targets (scripts/fuzz.sh --ci)" scripts/fuzz.sh --ci

echo "test.sh: every step passed; the time each took:" >&2
printf '%s\n' "${times[@]}" >&2
