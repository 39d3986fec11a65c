#!/usr/bin/env bash
# Install what crates/cli/tests/slurm.rs and docs/farm.md's one-node cluster need: Debian's
# Slurm (slurmctld, slurmd and the client commands) and munge, its authentication daemon.
# Nothing is started or enabled here: scripts/slurm/local-cluster.sh starts private daemons
# with their own configuration. Idempotent: packages already present are not reinstalled and
# apt's package lists are fetched only when something is missing. Needs root (or sudo) on
# Debian 12.
set -euo pipefail

packages=(
    slurm-wlm   # slurmctld, slurmd, sbatch, squeue, scontrol, sinfo
    munge       # munged, the credentials Slurm's daemons and clients check
)

missing=()
for p in "${packages[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q '^install ok installed$'; then
        missing+=("$p")
    fi
done

if [ ${#missing[@]} -eq 0 ]; then
    echo "install-slurm: all ${#packages[@]} packages already installed"
    exit 0
fi

sudo=()
if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "install-slurm: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
    sudo=(sudo)
fi

echo "install-slurm: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -qq
"${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-slurm: done"
