#!/usr/bin/env bash
# Install what crates/cli/tests/slurm.rs and docs/farm.md's one-node cluster need: Debian's
# Slurm (slurmctld, slurmd and the client commands) and munge, its authentication daemon.
# Nothing is started or enabled here: scripts/slurm/local-cluster.sh starts private daemons
# with their own configuration. Idempotent (scripts/apt-install.sh). Needs root (or sudo) on
# Debian 12.
set -euo pipefail

packages=(
    slurm-wlm   # slurmctld, slurmd, sbatch, squeue, scontrol, sinfo
    munge       # munged, the credentials Slurm's daemons and clients check
)

exec "$(dirname "$0")/apt-install.sh" install-slurm "${packages[@]}"
