#!/usr/bin/env bash
# A one-node Slurm on this machine, for the cluster tests.
#
#   tests/cluster/slurm.sh up DIR     install slurm-wlm and munge if missing, write a munge key
#                                     and a slurm.conf into DIR, start munged, slurmctld and
#                                     slurmd, wait until the node is idle
#   tests/cluster/slurm.sh down DIR   cancel its jobs, kill what is left of their steps, stop
#                                     exactly the daemons that `up DIR` started (by the
#                                     pids it recorded) and restore /etc/slurm/slurm.conf
#
# Snakemake's Slurm job step strips every SLURM_* variable, SLURM_CONF included,
# before its nested srun, which then reads /etc/slurm/slurm.conf: while this
# Slurm runs, its config is there too (a file found there is kept in DIR and put
# back by `down`). A Slurm or munge this script did not start is never stopped,
# read or reconfigured: if one runs, `up` says so and exits with status 1.
# Runs as root (it installs packages and starts daemons as root).
set -euo pipefail

usage() { echo "usage: $0 up|down DIR" >&2; exit 2; }
[ $# -eq 2 ] || usage
action=$1
mkdir -p "$2"
dir=$(cd "$2" && pwd)
etc_conf=/etc/slurm/slurm.conf
daemons=(munged slurmctld slurmd)
marker="# Written by tests/cluster/slurm.sh"

log() { echo "slurm.sh: $*" >&2; }

pid_file() { echo "$dir/$1.pid"; }

# A pid recorded by `up`, still alive and still the daemon it was (pids are reused).
live_pid() {
    local name=$1 file pid
    file=$(pid_file "$name")
    [ -s "$file" ] || return 1
    pid=$(cat "$file")
    [ -d "/proc/$pid" ] || return 1
    [ "$(cat "/proc/$pid/comm" 2>/dev/null)" = "$name" ] || return 1
    echo "$pid"
}

# Every pid below $1 in the process tree (children first found, then theirs).
descendants() {
    local child
    for child in $(pgrep -P "$1" || true); do
        echo "$child"
        descendants "$child"
    done
}

# Jobs still running when the daemons stop would outlive them: slurmstepd
# detaches from slurmd, so killing slurmd leaves each job step and the
# processes it runs behind. Cancel every job first, then kill what is left
# of the steps this Slurm started.
end_jobs() {
    local i pid pids
    if live_pid slurmctld >/dev/null; then
        SLURM_CONF="$dir/slurm.conf" scancel --full --partition=test 2>/dev/null || true
        for i in $(seq 100); do
            [ -z "$(our_steps)" ] && break
            sleep 0.1
        done
    fi
    for pid in $(our_steps); do
        pids="$pid $(descendants "$pid")"
        # shellcheck disable=SC2086 # one pid per word
        kill -KILL $pids 2>/dev/null || true
        log "killed job step $pid and the processes it ran"
    done
}

our_steps() {
    local pid
    for pid in $(pgrep -x slurmstepd || true); do
        # A step writes to the slurmd log of the Slurm that started it.
        if find "/proc/$pid/fd" -lname "$dir/slurmd.log" 2>/dev/null | grep -q .; then
            echo "$pid"
        fi
    done
}

stop_ours() {
    local name pid i
    end_jobs
    for name in slurmd slurmctld munged; do
        pid=$(live_pid "$name") || continue
        kill -TERM "$pid" 2>/dev/null || true
        for i in $(seq 50); do [ -d "/proc/$pid" ] || break; sleep 0.1; done
        if [ -d "/proc/$pid" ]; then kill -KILL "$pid" 2>/dev/null || true; fi
        log "stopped $name (pid $pid)"
    done
    rm -f "$dir"/*.pid
    if [ -f "$dir/etc-slurm.conf.ours" ]; then
        if cmp -s "$dir/etc-slurm.conf.ours" "$etc_conf" 2>/dev/null; then
            if [ -f "$dir/etc-slurm.conf.kept" ]; then
                mv "$dir/etc-slurm.conf.kept" "$etc_conf"
                log "restored the $etc_conf that was there before"
            else
                rm -f "$etc_conf"
            fi
        elif [ -f "$dir/etc-slurm.conf.kept" ]; then
            log "left $etc_conf alone: it changed while this Slurm ran; the file that was there" \
                "before is $dir/etc-slurm.conf.kept"
        else
            log "left $etc_conf alone: it changed while this Slurm ran"
        fi
    fi
    rm -f "$dir/etc-slurm.conf.ours"
}

down() {
    stop_ours
    log "down"
}

install_if_missing() {
    if command -v slurmctld >/dev/null && command -v slurmd >/dev/null && command -v munged >/dev/null \
        && command -v sbatch >/dev/null; then
        return
    fi
    log "installing slurm-wlm and munge from the Debian packages"
    DEBIAN_FRONTEND=noninteractive apt-get update -q >/dev/null
    DEBIAN_FRONTEND=noninteractive apt-get install -y -q slurm-wlm munge >/dev/null
}

refuse_foreign() {
    local name pid ours
    # slurmdbd too: this script never starts one, and one running means a Slurm of someone else's.
    for name in "${daemons[@]}" slurmdbd; do
        for pid in $(pgrep -x "$name" || true); do
            ours=$(live_pid "$name" || true)
            if [ "$pid" != "$ours" ]; then
                log "a $name this script did not start is running (pid $pid); leaving it alone and exiting"
                exit 1
            fi
        done
    done
}

write_config() {
    local host cpus mem_kb real_mb
    host=$(hostname -s)
    cpus=$(nproc)
    mem_kb=$(awk '/MemTotal/ {print $2}' /proc/meminfo)
    real_mb=$((mem_kb / 1024 * 3 / 4))  # below the machine's, as slurmd checks it against what it finds
    mkdir -p "$dir/state" "$dir/spool" "$dir/munge"
    head -c 1024 /dev/urandom > "$dir/munge/munge.key"
    chmod 400 "$dir/munge/munge.key"
    cat > "$dir/slurm.conf" <<CONF
$marker: a one-node test cluster on $host.
ClusterName=ite-test
SlurmctldHost=$host
SlurmctldPort=16817
SlurmdPort=16818
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/munge.socket
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SwitchType=switch/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/filetxt
JobCompLoc=$dir/jobcomp.txt
# Finished jobs stay visible to squeue (the status command without accounting) for an hour.
MinJobAge=3600
# Jobs that name no memory get this much per CPU, not the whole node.
DefMemPerCPU=1000
ReturnToService=2
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
NodeName=$host CPUs=$cpus RealMemory=$real_mb State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
}

up() {
    refuse_foreign
    install_if_missing
    if live_pid slurmctld >/dev/null || live_pid slurmd >/dev/null || live_pid munged >/dev/null; then
        log "a Slurm started from $dir runs already; run '$0 down $dir' first"
        exit 1
    fi
    trap 'log "start-up failed; stopping what was started"; stop_ours' ERR
    write_config
    mkdir -p /etc/slurm
    # A config of this script's own, left by an `up` without `down`, is not
    # worth keeping; keeping it would overwrite the file that was there first.
    if [ -e "$etc_conf" ] && ! head -n 1 "$etc_conf" | grep -qF "$marker"; then
        cp -p "$etc_conf" "$dir/etc-slurm.conf.kept"
    fi
    cp "$dir/slurm.conf" "$etc_conf"
    cp "$dir/slurm.conf" "$dir/etc-slurm.conf.ours"

    munged --force --key-file="$dir/munge/munge.key" --socket="$dir/munge/munge.socket" \
        --pid-file="$(pid_file munged)" --log-file="$dir/munged.log" --seed-file="$dir/munge/munge.seed"
    slurmctld -f "$dir/slurm.conf"
    slurmd -f "$dir/slurm.conf"

    local i state=""
    for i in $(seq 120); do
        state=$(SLURM_CONF="$dir/slurm.conf" sinfo -h -o %T 2>/dev/null | head -n 1 || true)
        [ "$state" = "idle" ] && break
        sleep 0.5
    done
    if [ "$state" != "idle" ]; then
        log "the node did not come up idle (state: '${state:-none}'); see $dir/slurmctld.log and $dir/slurmd.log"
        false
    fi
    trap - ERR
    log "up: node $(hostname -s) idle, $(nproc) CPUs; SLURM_CONF=$dir/slurm.conf (also $etc_conf)"
}

case "$action" in
    up) up ;;
    down) down ;;
    *) usage ;;
esac
