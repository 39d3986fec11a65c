#!/usr/bin/env bash
# Builds the shading lab's static files (docs/lab.md): illum-lab compiled to wasm32-unknown-unknown,
# its JavaScript bindings by wasm-bindgen (the CLI at exactly the wasm-bindgen crate's version in
# Cargo.lock), the page (crates/lab/web) and the scenes and models the page offers.
#
#   scripts/build-lab.sh [OUT]     OUT defaults to $CARGO_TARGET_DIR/lab (target/lab), where
#                                  `illum lab` looks; any static web server can serve OUT.
#
# Fails loudly when the wasm32 target or wasm-bindgen is missing (scripts/install-lab.sh
# installs both) or the build fails.
set -euo pipefail
cd "$(dirname "$0")/.."
target_dir=${CARGO_TARGET_DIR:-$PWD/target}
out=${1:-$target_dir/lab}

want=$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/version = |"/, ""); print; exit }' Cargo.lock)
if ! command -v wasm-bindgen >/dev/null; then
    echo "build-lab.sh: wasm-bindgen not found; run scripts/install-lab.sh (wasm-bindgen-cli $want)" >&2
    exit 1
fi
have=$(wasm-bindgen --version | awk '{ print $2 }')
if [ "$have" != "$want" ]; then
    echo "build-lab.sh: wasm-bindgen $have, but Cargo.lock has wasm-bindgen $want; run scripts/install-lab.sh" >&2
    exit 1
fi
if command -v rustup >/dev/null && ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
    echo "build-lab.sh: the wasm32-unknown-unknown target is missing; run scripts/install-lab.sh" >&2
    exit 1
fi

# WebAssembly SIMD (in every current browser) lets glam use 128-bit vectors: Phong shading is
# about 1.3-1.6 times as fast (docs/performance-log.md, "The lab"). Only the wasm32 target gets the flag.
export CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUSTFLAGS="-C target-feature=+simd128"
cargo build -p illum-lab --target wasm32-unknown-unknown --release --locked
rm -rf "$out.tmp"
mkdir -p "$out.tmp/pkg" "$out.tmp/scenes" "$out.tmp/assets/bunny"
wasm-bindgen --target web --no-typescript --out-dir "$out.tmp/pkg" \
    "$target_dir/wasm32-unknown-unknown/release/illum_lab.wasm"
cp crates/lab/web/* "$out.tmp/"
cp scenes/*.toml scenes/*.obj scenes/*.mtl "$out.tmp/scenes/"
cp assets/bunny/bunny.obj "$out.tmp/assets/bunny/"
# Replace the old folder only once the new one is complete.
rm -rf "$out"
mv "$out.tmp" "$out"
echo "build-lab.sh: the lab is in $out ($(du -sh "$out/pkg/illum_lab_bg.wasm" | cut -f1) of wasm)"
