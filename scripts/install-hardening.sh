#!/usr/bin/env bash
# Installs what the hardening steps of scripts/test.sh need (docs/reliability.md): valgrind for
# scripts/sanitize.sh (apt), cargo-fuzz for scripts/fuzz.sh (cargo), and checks that the nightly
# toolchain cargo-fuzz builds with is there. Idempotent: nothing is fetched when all is present.
# apt needs root (or sudo) on Debian 12.
set -euo pipefail

"$(dirname "$0")/apt-install.sh" install-hardening valgrind

if ! cargo +nightly --version >/dev/null 2>&1; then
    echo "install-hardening: the nightly toolchain is missing; installing it with rustup" >&2
    rustup toolchain install nightly --profile minimal
fi

if ! cargo fuzz --version >/dev/null 2>&1; then
    echo "install-hardening: installing cargo-fuzz" >&2
    cargo install cargo-fuzz --locked
fi
echo "install-hardening: $(valgrind --version), $(cargo +nightly --version), $(cargo fuzz --version)"
