#!/usr/bin/env bash
# Runs illum's whole test suite on a fresh Debian 12 machine with a Rust toolchain: installs what
# the tests need (Mesa's software OpenGL, GLU, freeglut, Xvfb and a C compiler, for the GL
# conformance tests against llvmpipe; Slurm and munge, for the render-farm test
# crates/cli/tests/slurm.rs; valgrind, the nightly toolchain and cargo-fuzz, for the hardening
# steps; the wasm32 target, wasm-bindgen-cli, chromium and playwright-core for the lab), then
# `cargo test --workspace`, the SIMD identity tests again in the release profile, the lab's
# browser suite (scripts/test-lab.sh, which fails loudly if
# the wasm build or the browser is missing), then the hardening steps of docs/reliability.md:
# every GL conformance program under valgrind and ASan/UBSan (scripts/sanitize.sh), and every
# fuzz target for a fixed number of inputs under ASan (scripts/fuzz.sh --ci).
set -euo pipefail
cd "$(dirname "$0")/.."

if [ "$(id -u)" = 0 ]; then
    scripts/install-mesa.sh
    scripts/install-slurm.sh
    scripts/install-hardening.sh
else
    echo "test.sh: not root; assuming Mesa, freeglut, Xvfb, gcc, slurm-wlm, munge, valgrind and cargo-fuzz are installed" >&2
fi
# Not root: it installs what it may (the wasm target, wasm-bindgen, playwright-core) and fails
# on a missing chromium.
scripts/install-lab.sh

cargo test --workspace --locked "$@"
# The SIMD lane code must give the same bits at every width (AVX-512, AVX2, baseline) as the
# optimiser compiles it for a release: its identity tests again, in the release profile.
echo "test.sh: the SIMD identity tests in the release profile" >&2
cargo test --release --locked -p illum-accel -p illum-pathtrace --lib -- every_instruction_set every_simd_width
echo "test.sh: the lab in chromium (scripts/test-lab.sh)" >&2
scripts/test-lab.sh
echo "test.sh: the GL conformance programs under valgrind and ASan/UBSan" >&2
scripts/sanitize.sh
echo "test.sh: the fuzz targets (scripts/fuzz.sh --ci)" >&2
scripts/fuzz.sh --ci
