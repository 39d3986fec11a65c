#!/bin/sh
# Builds bench/embree/embree_bench against Debian's Embree 3 (apt-get install libembree-dev).
# -ffp-contract=off and no -ffast-math: the mesh and rays must be bit-identical to the Rust
# benchmark's, which uses no fused multiply-add.
set -eu
here=$(dirname "$0")
${CC:-cc} -O2 -std=c11 -D_POSIX_C_SOURCE=200809L -Wall -Wextra -ffp-contract=off -fopenmp \
    "$here/embree_bench.c" -o "$here/embree_bench" -lembree3 -lm
