# A throw-away single-node Slurm on localhost for the Slurm back end's test:
# munged with its own key and socket, slurmctld and slurmd with a minimal
# slurm.conf, all state, spool, logs and pid files under one directory, on
# two free ports, so a second run (or a run beside another) never meets this
# one's daemons.  Sourced; needs root and Debian's slurm-wlm and munge.
#   slurm_cluster_start DIR   -> 0 ready (exports SLURM_CONF), else prints why
#   slurm_cluster_stop        -> cancels the jobs, stops the daemons it started
SLURM_CLUSTER_DIR=
slurm_cluster_why() { echo "slurm cluster: $*" >&2; }

slurm_free_port() {
    python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

slurm_cluster_start() {
    local d=$1 p
    SLURM_CLUSTER_DIR=$d
    if [ "$(id -u)" -ne 0 ]; then slurm_cluster_why "not root (slurmd must run as root)"; return 1; fi
    for p in munged slurmctld slurmd sbatch squeue scancel scontrol python3; do
        command -v "$p" >/dev/null 2>&1 || { slurm_cluster_why "$p is not installed (apt-get install slurm-wlm munge)"; return 1; }
    done
    mkdir -p "$d/munge" "$d/state" "$d/spool" "$d/log" || return 1
    chmod 700 "$d/munge"
    dd if=/dev/urandom of="$d/munge/munge.key" bs=1024 count=1 status=none
    chmod 400 "$d/munge/munge.key"
    local sock="$d/munge/munge.socket"
    munged --force --socket="$sock" --key-file="$d/munge/munge.key" --pid-file="$d/munge/munged.pid" \
        --log-file="$d/log/munged.log" --seed-file="$d/munge/seed" >"$d/log/munged.out" 2>&1 ||
        { slurm_cluster_why "munged did not start: $(tail -3 "$d/log/munged.out" "$d/log/munged.log" 2>/dev/null)"; return 1; }
    local cport dport cpus
    cport=$(slurm_free_port); dport=$(slurm_free_port)
    while [ "$dport" = "$cport" ]; do dport=$(slurm_free_port); done
    cpus=$(nproc)
    cat >"$d/slurm.conf" <<CONF
ClusterName=suffsimtest$$
SlurmctldHost=localhost
SlurmctldPort=$cport
SlurmdPort=$dport
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$sock
StateSaveLocation=$d/state
SlurmdSpoolDir=$d/spool/%n
SlurmctldPidFile=$d/slurmctld.pid
SlurmdPidFile=$d/slurmd.pid
SlurmctldLogFile=$d/log/slurmctld.log
SlurmdLogFile=$d/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
ReturnToService=2
SlurmdTimeout=60
KillWait=5
MinJobAge=600
MaxArraySize=10001
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=test Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
    export SLURM_CONF="$d/slurm.conf"
    slurmctld -f "$SLURM_CONF" >"$d/log/slurmctld.out" 2>&1 ||
        { slurm_cluster_why "slurmctld did not start: $(tail -5 "$d/log/slurmctld.out" "$d/log/slurmctld.log" 2>/dev/null)"; return 1; }
    slurmd -f "$SLURM_CONF" -N localhost >"$d/log/slurmd.out" 2>&1 ||
        { slurm_cluster_why "slurmd did not start: $(tail -5 "$d/log/slurmd.out" "$d/log/slurmd.log" 2>/dev/null)"; return 1; }
    local k state
    for k in $(seq 1 60); do
        state=$(sinfo -h -N -o '%T' 2>/dev/null | head -1)
        case "$state" in idle*|mixed*|allocated*) return 0 ;; esac
        sleep 0.5
    done
    slurm_cluster_why "the node did not become idle (state '$state'): $(tail -5 "$d/log/slurmd.log" "$d/log/slurmctld.log" 2>/dev/null)"
    return 1
}

slurm_pid_of() { [ -s "$1" ] && cat "$1"; }

slurm_cluster_stop() {
    local d=$SLURM_CLUSTER_DIR f pid k
    [ -n "$d" ] || return 0
    if [ -s "$d/slurmctld.pid" ]; then
        scancel --full --quiet --user=root 2>/dev/null
        for k in $(seq 1 40); do
            [ -z "$(squeue -h -o %i 2>/dev/null)" ] && break
            sleep 0.5
        done
    fi
    for f in slurmd.pid slurmctld.pid munge/munged.pid; do
        pid=$(slurm_pid_of "$d/$f") || continue
        kill "$pid" 2>/dev/null
        for k in $(seq 1 40); do kill -0 "$pid" 2>/dev/null || break; sleep 0.25; done
        kill -9 "$pid" 2>/dev/null
    done
    # Job step daemons outlive slurmd only while their tasks run: kill the
    # ones of this cluster (their command line names its spool directory's node).
    for pid in $(pgrep -x slurmstepd 2>/dev/null); do
        grep -qs "$d" "/proc/$pid/environ" && kill -9 "$pid" 2>/dev/null
    done
    SLURM_CLUSTER_DIR=
    return 0
}
