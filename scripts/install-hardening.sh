#!/usr/bin/env bash
# Installs what the hardening steps of scripts/test.sh need (docs/reliability.md): valgrind for
# scripts/sanitize.sh (apt), and checks that the nightly toolchain scripts/fuzz.sh builds the
# fuzz targets with (-Zsanitizer=address) is there.
# No cargo-fuzz: fuzz.sh passes the flags it would. Idempotent: nothing is fetched when all is
# present. apt needs root (or sudo) on Debian 12.
set -euo pipefail

"$(dirname "$0")/apt-install.sh" install-hardening valgrind g++

if ! cargo +nightly --version >/dev/null 2>&1; then
    echo "install-hardening: the nightly toolchain is missing; installing it with rustup" >&2
    rustup toolchain install nightly --profile minimal
fi
echo "install-hardening: $(valgrind --version), $(cargo +nightly --version)"
