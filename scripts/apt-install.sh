#!/usr/bin/env bash
# Installs the Debian packages named that are not installed yet, for the install-*.sh scripts:
#
#   scripts/apt-install.sh WHO PACKAGE...
#
# WHO names the caller in the messages. Idempotent: packages already present are not
# reinstalled and apt's package lists are fetched only when something is missing. Needs root
# (or sudo) when something is missing; Debian 12.
set -euo pipefail

who=${1:?usage: apt-install.sh WHO PACKAGE...}
shift
missing=()
for p in "$@"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q '^install ok installed$'; then
        missing+=("$p")
    fi
done

if [ ${#missing[@]} -eq 0 ]; then
    echo "$who: all $# package(s) already installed"
    exit 0
fi

sudo=()
if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "$who: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
    sudo=(sudo)
fi

echo "$who: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -qq
"${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "$who: done"
