#!/usr/bin/env bash
# Installs what the shading lab's build and browser tests need (docs/lab.md): the
# wasm32-unknown-unknown target (the `illum` binary's build script compiles the lab for it, so
# this runs before the first build), Debian's chromium,
# and the pinned playwright-core (crates/lab/browser's package-lock.json). No wasm-bindgen: the
# lab's JavaScript glue is hand-written (crates/lab/web/illum_lab.js). Idempotent and quick when
# all is present; fails loudly otherwise.
set -euo pipefail
cd "$(dirname "$0")/.."

fail() { echo "install-lab: $*" >&2; exit 1; }

if command -v rustup >/dev/null; then
    if ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
        echo "install-lab: adding the wasm32-unknown-unknown target"
        rustup target add wasm32-unknown-unknown
    fi
else
    rustc --print target-list >/dev/null
    echo "install-lab: no rustup; assuming the wasm32-unknown-unknown standard library is installed" >&2
fi

if ! command -v chromium >/dev/null; then
    [ "$(id -u)" = 0 ] || fail "chromium is missing; install Debian's: apt-get install chromium chromium-driver"
    "$(dirname "$0")/apt-install.sh" install-lab chromium chromium-driver >/dev/null
fi
chromium --version >/dev/null 2>&1 || fail "chromium does not run"

command -v node >/dev/null || fail "node is missing (playwright-core $(grep -o '"playwright-core": "[^"]*"' crates/lab/browser/package.json) needs Node.js 20 or newer)"
node_major=$(node -p 'process.versions.node.split(".")[0]')
[ "$node_major" -ge 20 ] || fail "node $(node --version) is too old: playwright-core needs Node.js 20 or newer"
lock_version=$(node -p 'require("./crates/lab/browser/package-lock.json").packages["node_modules/playwright-core"].version')
installed=$(node -p 'try { require("./crates/lab/browser/node_modules/playwright-core/package.json").version } catch { "" }')
if [ "$installed" != "$lock_version" ]; then
    echo "install-lab: installing playwright-core $lock_version (npm ci; no browser is downloaded)"
    (cd crates/lab/browser && PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund)
fi
echo "install-lab: wasm32 target, $(chromium --version 2>/dev/null | head -1), playwright-core $lock_version"
