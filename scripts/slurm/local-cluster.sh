#!/usr/bin/env bash
# Starts or stops a one-node Slurm cluster on this machine, with every file in DIR: a munge
# daemon with its own key, socket, pid and log files, and slurmctld and slurmd on loopback
# ports that are free, configured by DIR/slurm.conf (proctrack/linuxproc, task/none,
# select/cons_tres, no accounting). For trying docs/farm.md's job array without a cluster and
# for crates/cli/tests/slurm.rs. Needs Debian's slurm-wlm and munge (scripts/install-slurm.sh);
# runs as root (or as a user, for whom slurmd's limits apply).
#
#   scripts/slurm/local-cluster.sh start DIR   # prints the line: export SLURM_CONF=DIR/slurm.conf
#   scripts/slurm/local-cluster.sh stop DIR    # stops the three daemons by their pid files
set -euo pipefail

usage() { echo "usage: $0 start|stop DIR" >&2; exit 2; }
[ $# -eq 2 ] || usage
cmd=$1
mkdir -p "$2"
dir=$(cd "$2" && pwd)
conf=$dir/slurm.conf

# Stops the daemon whose pid file is $1, waiting up to 10 s for it to end.
stop_one() {
    local pidfile=$1 pid
    [ -f "$pidfile" ] || return 0
    pid=$(cat "$pidfile")
    if [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null; then
        kill "$pid" 2>/dev/null || true
        for _ in $(seq 100); do
            kill -0 "$pid" 2>/dev/null || break
            sleep 0.1
        done
        if kill -0 "$pid" 2>/dev/null; then
            kill -9 "$pid" 2>/dev/null || true
        fi
    fi
    rm -f "$pidfile"
}

# Waits up to 10 s for the daemon that just forked to write its pid file $1.
wait_pidfile() {
    for _ in $(seq 100); do
        [ -s "$1" ] && return 0
        sleep 0.1
    done
    echo "local-cluster: no pid file $1 after 10 s" >&2
    return 1
}

# Is TCP port $1 on 127.0.0.1 free (nothing accepts a connection there)?
port_free() {
    ! (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null
}

# A free port at or above $1, other than $2.
free_port() {
    local p=$1
    while ! port_free "$p" || [ "$p" = "${2:-}" ]; do
        p=$((p + 1))
    done
    echo "$p"
}

stop_all() {
    stop_one "$dir/run/slurmd.pid"
    stop_one "$dir/run/slurmctld.pid"
    stop_one "$dir/run/munged.pid"
}

case $cmd in
start)
    # A start that fails half-way stops what it started, so no daemon outlives it.
    ready=0
    trap '[ "$ready" = 1 ] || stop_all' EXIT
    for c in munged slurmctld slurmd sbatch sinfo scontrol; do
        if ! command -v "$c" >/dev/null; then
            echo "local-cluster: \`$c\` not found: install Debian's slurm-wlm and munge (scripts/install-slurm.sh)" >&2
            exit 1
        fi
    done
    mkdir -p "$dir/munge" "$dir/state" "$dir/spool" "$dir/log" "$dir/run"
    chmod 700 "$dir/munge"
    if [ ! -f "$dir/munge/munge.key" ]; then
        dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
        chmod 400 "$dir/munge/munge.key"
    fi
    socket=$dir/munge/munge.socket
    munged --force --key-file="$dir/munge/munge.key" --socket="$socket" \
        --pid-file="$dir/run/munged.pid" --log-file="$dir/log/munged.log" --seed-file="$dir/munge/munged.seed"
    wait_pidfile "$dir/run/munged.pid"

    host=$(hostname -s)
    user=$(id -un)
    cpus=$(nproc)
    # Ports from a range that depends on this shell's pid, so that two clusters started at
    # once (two test runs) seldom probe the same ones.
    base=$((20000 + ($$ % 2000) * 10))
    ctld_port=$(free_port "$base")
    d_port=$(free_port $((ctld_port + 1)) "$ctld_port")
    cat > "$conf" <<CONF
# One-node Slurm for illum's farm test (scripts/slurm/local-cluster.sh).
ClusterName=illum
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$d_port
SlurmUser=$user
SlurmdUser=$user
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/builtin
# Schedule as soon as a job ends or arrives, not on the default multi-second period.
SchedulerParameters=sched_min_interval=0,batch_sched_delay=0,sched_interval=1
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
ReturnToService=2
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/run/slurmctld.pid
SlurmdPidFile=$dir/run/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=farm Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
    export SLURM_CONF=$conf
    slurmctld -f "$conf"
    wait_pidfile "$dir/run/slurmctld.pid"
    slurmd -f "$conf"
    wait_pidfile "$dir/run/slurmd.pid"
    # Ready when the node is idle.
    for _ in $(seq 300); do
        state=$(sinfo -h -o %T 2>/dev/null || true)
        [ "$state" = idle ] && break
        sleep 0.2
    done
    if [ "$state" != idle ]; then
        echo "local-cluster: the node is not idle after 60 s (state: ${state:-none}); logs in $dir/log:" >&2
        tail -n 20 "$dir"/log/*.log >&2 || true
        exit 1
    fi
    ready=1
    echo "export SLURM_CONF=$conf"
    ;;
stop)
    stop_all
    ;;
*)
    usage
    ;;
esac
