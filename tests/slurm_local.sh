# Sourced (bash): a one-node Slurm cluster on this machine, for tests/test_slurm_cluster.sh and
# tests/slurm_throughput.sh. slurm_local_start <work folder> writes a configuration to a fresh temporary folder
# (its own munge key and socket, its own ports, state and spool folders, proctrack/linuxproc, task/none; this host
# as the only node, with its CPU count and half its memory), starts munged, slurmctld and slurmd, and exports
# SLURM_CONF. A trap on EXIT stops every process it started, by process id (the daemons, their children, the
# slurmstepd of our jobs: the jobs in jobs_ids are cancelled first), checks that none is left (exit 1 if one is)
# and removes the folder; the logs are copied to <work folder>/slurm-logs. Exits 77 ("SKIPPED: reason") when the
# cluster cannot run here: not root, slurm-wlm or munge not installed (cmake/install-deps.sh installs them).
# Helpers: wait_for <seconds> <what> <command...> (bounded: a guard against a hang, not a timing assertion),
# state <job id>, ended <job id>, fail <message>, log <message>.

skip() {
  echo "SKIPPED: $*"
  exit 77
}
[[ $(id -u) == 0 ]] || skip "slurmd must run as root to start jobs, and this test runs as $(id -un)"
for c in munged mungekey slurmctld slurmd sbatch squeue scontrol scancel sinfo; do
  command -v "$c" >/dev/null || skip "$c not found (slurm-wlm and munge are installed by cmake/install-deps.sh)"
done

tmp=""      # the cluster's folder
pids=()      # every daemon started here, in start order
pid_names=() # and its process name
jobs_ids=() # every job sent, for scancel at the end

log() { echo "[$(date +%T)] $*"; }
fail() {
  echo "FAIL: $*" >&2
  exit 1
}

# The processes to stop: the daemons, their children (slurmctld's slurmscriptd) and any slurmstepd that serves
# our spool folder (they leave slurmd's tree). From /proc: procps may be missing on a fresh machine.
procs() { # "pid ppid comm" of every process, with bash builtins only (fast, no fork per process)
  local f line rest comm ppid
  for f in /proc/[0-9]*/stat; do
    { read -r line <"$f"; } 2>/dev/null || continue
    comm=${line#*\(} comm=${comm%\)*} rest=${line##*\) }
    read -r _ ppid _ <<<"$rest"
    f=${f#/proc/}
    echo "${f%/stat} $ppid $comm"
  done
}
comm_of() { # the name of process <pid>, empty once it has exited (a zombie counts as exited)
  local line
  { read -r line <"/proc/$1/stat"; } 2>/dev/null || return 0
  [[ ${line##*\) } == Z* ]] && return 0
  line=${line#*\(}
  echo "${line%\)*}"
}
children() { procs | while read -r p pp _; do [[ $pp == "$1" ]] && echo "$p"; done; }
stepds() {
  procs | while read -r p _ comm; do
    [[ $comm == slurmstepd* ]] && ls -l "/proc/$p/fd" 2>/dev/null | grep -q "$tmp/" && echo "$p"
  done
}
ours() {
  local k
  for k in "${!pids[@]}"; do
    [[ $(comm_of "${pids[k]}") == "${pid_names[k]}" ]] && echo "${pids[k]}" && children "${pids[k]}"
  done
  stepds
}

exec {out_fd}>&1 {err_fd}>&2 # the script's own stdout and stderr, for cleanup()
cleanup() {
  local rc=$?
  trap - EXIT INT TERM
  exec 1>&"$out_fd" 2>&"$err_fd" # a signal may come while a command's output is redirected (wait_for)
  [[ -n $tmp ]] || exit "$rc"
  if [[ ${#jobs_ids[@]} -gt 0 ]] && kill -0 "${pids[1]:-0}" 2>/dev/null; then
    scancel "${jobs_ids[@]}" 2>/dev/null
    for _ in $(seq 100); do # at most 10 s for the jobs' steps to end
      [[ -z $(stepds) ]] && break
      sleep 0.1
    done
  fi
  # Daemons in reverse start order: slurmd, slurmctld (it stops slurmscriptd), munged. SIGTERM, then SIGKILL.
  # A process is signalled only while its pid still has the name it had (a pid may be reused once it exits).
  local p left
  local -A name=()
  for p in $(ours | sort -u); do
    name[$p]=$(comm_of "$p")
  done
  for ((i = ${#pids[@]} - 1; i >= 0; --i)); do
    p=${pids[i]}
    [[ -n ${name[$p]:-} ]] || continue
    kill -TERM "$p" 2>/dev/null
    for _ in $(seq 100); do
      [[ $(comm_of "$p") == "${name[$p]}" ]] || break
      sleep 0.1
    done
  done
  for p in "${!name[@]}"; do
    [[ $(comm_of "$p") == "${name[$p]}" ]] && kill -KILL "$p" 2>/dev/null
  done
  for _ in $(seq 100); do # at most 10 s for the killed ones to be gone (a guard, not a timing)
    left=""
    for p in "${!name[@]}"; do
      [[ $(comm_of "$p") == "${name[$p]}" ]] && left+=" $p"
    done
    [[ -z $left ]] && break
    sleep 0.1
  done
  left=""
  for p in "${!name[@]}"; do
    [[ $(comm_of "$p") == "${name[$p]}" ]] && left+=" $p (${name[$p]})"
  done
  for p in $(ours | sort -u); do
    left+=" $p ($(comm_of "$p"))"
  done
  if [[ -n ${left// /} ]]; then
    echo "FAIL: processes left running: $left" >&2
    rc=1
  else
    log "stopped ${#pids[@]} daemons (${pids[*]}) and their children; nothing of this test is left running"
  fi
  cp -r "$tmp/log" "$work/slurm-logs" 2>/dev/null
  if [[ $rc != 0 && $rc != 77 ]]; then
    for f in "$tmp"/log/*; do
      echo "---- $f (last lines)" >&2
      tail -n 15 "$f" >&2
    done
  fi
  rm -rf "$tmp"
  exit "$rc"
}
# Bounded wait: wait_for <seconds> <what> <command...>.
wait_for() {
  local limit=$1 what=$2
  shift 2
  local end=$((SECONDS + limit))
  until "$@" >/dev/null 2>&1; do
    ((SECONDS < end)) || fail "$what: not after $limit s"
    sleep 0.25
  done
}
free_port() { ! (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }
pick_port() {
  local p
  for _ in $(seq 50); do
    p=$((20000 + RANDOM % 30000))
    free_port "$p" && free_port "$((p + 1))" && echo "$p" && return 0
  done
  return 1
}
state() { scontrol show job "$1" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | head -n 1; }
ended() { [[ $(state "$1") =~ ^(COMPLETED|FAILED|CANCELLED|TIMEOUT|NODE_FAIL|OUT_OF_MEMORY|PREEMPTED)$ ]]; }

slurm_local_start() { # slurm_local_start <work folder>
  work=$1
  rm -rf "$work" && mkdir -p "$work"
  # Short paths: munge and slurmstepd make Unix sockets in these folders (at most 107 characters).
  tmp=$(mktemp -d /tmp/hvs-slurm.XXXXXX) || exit 1
  chmod 755 "$tmp" # munged wants its socket's folders searchable by everyone
  trap cleanup EXIT
  trap 'exit 1' INT TERM
  export SLURM_CONF=$tmp/slurm.conf
  # ---- munged with its own key and socket
  mkdir -p "$tmp"/{munge,state,spool,log}
  mungekey --create --keyfile="$tmp/munge/munge.key" >"$tmp/log/mungekey.log" 2>&1 ||
    skip "mungekey cannot create a munge key: $(cat "$tmp/log/mungekey.log")"
  munged -F --socket="$tmp/munge/socket" --key-file="$tmp/munge/munge.key" --pid-file="$tmp/munge/munged.pid" \
    --seed-file="$tmp/munge/seed" --log-file="$tmp/log/munged.log" >"$tmp/log/munged.out" 2>&1 &
  pids+=($!)
  pid_names+=(munged)
  wait_for 20 "munged's socket" test -S "$tmp/munge/socket"
  log "munged running (pid ${pids[0]})"

  # ---- slurm.conf: this host as the only node, with its real CPU count and memory
  host=$(hostname -s)
  cpus=$(nproc)
  mem=$(($(awk '/^MemTotal:/ {print $2}' /proc/meminfo) / 1024 / 2))
  port=$(pick_port) || fail "no free pair of ports"
  cat >"$SLURM_CONF" <<EOF
ClusterName=hvstest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$tmp/munge/socket
CredType=cred/munge
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
MailProg=/bin/true
ReturnToService=2
KillWait=10
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=hvs Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
  slurmctld -D -f "$SLURM_CONF" >"$tmp/log/slurmctld.out" 2>&1 &
  pids+=($!)
  pid_names+=(slurmctld)
  wait_for 30 "slurmctld answering" scontrol ping
  slurmd -D -f "$SLURM_CONF" >"$tmp/log/slurmd.out" 2>&1 &
  pids+=($!)
  pid_names+=(slurmd)
  node_idle() { [[ $(sinfo -h -n "$host" -o %t 2>/dev/null) == idle ]]; }
  wait_for 60 "node $host idle" node_idle
  log "slurmctld (pid ${pids[1]}, port $port) and slurmd (pid ${pids[2]}, port $((port + 1))) running; node $host, $cpus CPUs"
}
