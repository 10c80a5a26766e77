#!/usr/bin/env bash
# `make test-slurm`: the distributed path on a real, throw-away single-node SLURM cluster.
#
#  1. runs EXPERIMENT unsharded (the reference);
#  2. starts munged, slurmctld and slurmd as root on this machine, all state in a temporary
#     folder (own munge key and socket, own ports: a SLURM installation already on the machine
#     is not touched), and waits until the node is idle;
#  3. submits experiments/slurm_sweep.sbatch as a job array of SHARDS tasks and its merge job
#     (afterok dependency), exactly as docs/cluster-runs.md tells users to, and waits for both
#     (bounded by SLURM_TEST_TIMEOUT);
#  4. `swarmbench compare`s the merged folder with the reference: every non-timing column of
#     summary.parquet and steps.parquet must be identical;
#  5. stops the daemons and removes the folder, also on failure or interrupt (the folder is
#     kept on failure, for its logs).
# Every wait has a timeout; a daemon that does not come up fails the test with its log.
#
# Usage: tests/slurm/test_slurm.sh SWARMBENCH_BINARY [EXPERIMENT.toml] [SHARDS]
# Environment: SLURM_TEST_TIMEOUT (s, default 600) bounds the jobs; SLURM_TEST_PORT (default
# 16817) is slurmctld's port, slurmd's is the next one; SLURM_TEST_KEEP=1 keeps the folder.
set -euo pipefail

bin="$(realpath "${1:?usage: $0 SWARMBENCH_BINARY [EXPERIMENT.toml] [SHARDS]}")"
experiment="${2:-tests/slurm/sweep_beta2_small.toml}"
shards="${3:-4}"
job_timeout="${SLURM_TEST_TIMEOUT:-600}"
port="${SLURM_TEST_PORT:-16817}"
cd "$(dirname "$0")/../.."   # the repository root: where users run sbatch from
sbatch_script=experiments/slurm_sweep.sbatch

t0=$(date +%s)
say() { echo "test-slurm: [+$(( $(date +%s) - t0 )) s] $*"; }
fail() { echo "test-slurm: FAILED: $*" >&2; exit 1; }
[ "$(id -u)" -eq 0 ] || fail "must run as root (it starts slurmctld, slurmd and munged)"
[ -x "$bin" ] || fail "$bin is not an executable"
[ -f "$experiment" ] || fail "no experiment file $experiment"
[[ "$shards" =~ ^[1-9][0-9]*$ ]] || fail "SHARDS must be a positive integer, got $shards"
for c in munged munge unmunge slurmctld slurmd sbatch squeue sinfo scontrol scancel; do
  command -v "$c" >/dev/null || fail "$c not found: install munge and slurm-wlm (make test-slurm does)"
done

tmp="$(mktemp -d /tmp/swarmbench-slurm.XXXXXX)"
export SLURM_CONF="$tmp/slurm.conf"
ok=0
declare -A pids=()

# Stops what this script started, in reverse order, waiting (bounded) for each to exit.
stop() {
  local name="$1" pid="${pids[$1]:-}"
  [ -n "$pid" ] || return 0
  if kill -0 "$pid" 2>/dev/null; then
    kill -TERM "$pid" 2>/dev/null || true
    for _ in $(seq 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    if kill -0 "$pid" 2>/dev/null; then
      say "$name (pid $pid) ignored SIGTERM for 10 s: SIGKILL"
      kill -KILL "$pid" 2>/dev/null || true
    fi
  fi
  wait "$pid" 2>/dev/null || true
  unset "pids[$name]"
}
cleanup() {
  local rc=$?
  trap - EXIT INT TERM
  if [ -n "${pids[slurmctld]:-}" ]; then
    # Cancel whatever is still queued or running, and let slurmd reap its job steps.
    scancel --quiet --full "--user=$(id -un)" 2>/dev/null || true
    for _ in $(seq 100); do [ -z "$(squeue -h -o %i 2>/dev/null)" ] && break; sleep 0.1; done
  fi
  stop slurmd; stop slurmctld; stop munged
  if [ "$ok" = 1 ] && [ "${SLURM_TEST_KEEP:-0}" != 1 ]; then
    rm -rf "$tmp"
  else
    if [ "$ok" != 1 ]; then
      for log in "$tmp"/log/*; do [ -f "$log" ] && { echo "---- $log (last 25 lines)"; tail -n 25 "$log"; }; done >&2
    fi
    say "kept $tmp"
  fi
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# Polls COMMAND until it succeeds, for at most SECONDS, while DAEMON is alive; fails with WHAT.
wait_for() {
  local seconds="$1" daemon="$2" what="$3"; shift 3
  local deadline=$(( $(date +%s) + seconds ))
  until "$@" >/dev/null 2>&1; do
    kill -0 "${pids[$daemon]}" 2>/dev/null || fail "$daemon exited at start-up (its log follows): $what"
    [ "$(date +%s)" -lt "$deadline" ] || fail "$what within $seconds s"
    sleep 0.5
  done
}

mkdir -p "$tmp"/{log,munge,state,spool,reference,shards,merged}

say "reference: $experiment unsharded"
"$bin" run "$experiment" --out "$tmp/reference" >"$tmp/log/reference.log" 2>&1 || fail "the unsharded run failed (log: $tmp/log/reference.log)"
refs=( "$tmp/reference"/*/ )
[ "${#refs[@]}" -eq 1 ] && [ -d "${refs[0]}" ] || fail "the unsharded run should write one folder, wrote: ${refs[*]}"
name="$(basename "${refs[0]}")"

say "munged (own key and socket in $tmp/munge)"
chmod 700 "$tmp/munge"
dd if=/dev/urandom of="$tmp/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$tmp/munge/munge.key"
socket="$tmp/munge/munge.socket"
munged --foreground --force --key-file="$tmp/munge/munge.key" --socket="$socket" \
  --pid-file="$tmp/munge/munged.pid" --seed-file="$tmp/munge/munged.seed" --log-file="$tmp/log/munged.log" \
  >>"$tmp/log/munged.log" 2>&1 &
pids[munged]=$!
munge_roundtrip() { munge -n -S "$socket" | unmunge -S "$socket"; }
wait_for 20 munged "munged did not answer on $socket" munge_roundtrip

host="$(hostname -s)"
cpus="$(nproc)"
# The node's CPUs and topology as slurmd detects them (CPUs=nproc if it cannot tell).
hardware="$(slurmd -C 2>/dev/null | sed -n 's/^NodeName=[^ ]* \(CPUs=.*ThreadsPerCore=[0-9]*\).*/\1/p')"
cat >"$SLURM_CONF" <<EOF
# Written by tests/slurm/test_slurm.sh: a single-node cluster without cgroups or accounting.
ClusterName=swarmbench-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$(( port + 1 ))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SlurmdParameters=config_overrides
ReturnToService=2
MpiDefault=none
MailProg=/bin/true
MinJobAge=600
NodeName=$host NodeAddr=127.0.0.1 ${hardware:-CPUs=$cpus} State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF

say "slurmctld and slurmd (node $host, $cpus CPUs, ports $port-$(( port + 1 )))"
slurmctld -D -i >"$tmp/log/slurmctld.out" 2>&1 &
pids[slurmctld]=$!
ctld_up() { scontrol ping | grep -q 'is UP'; }
wait_for 30 slurmctld "slurmctld did not answer \`scontrol ping\`" ctld_up
slurmd -D -N "$host" >"$tmp/log/slurmd.out" 2>&1 &
pids[slurmd]=$!
node_idle() { sinfo -h -n "$host" -o %T | grep -qx idle; }
wait_for 60 slurmd "node $host did not become idle in \`sinfo\`" node_idle

say "sbatch --array=0-$(( shards - 1 )) $sbatch_script $experiment, then its merge job"
export SWARMBENCH="$bin" SWARMBENCH_SHARDS="$tmp/shards" SWARMBENCH_OUT="$tmp/merged"
array=$(sbatch --parsable --array=0-$(( shards - 1 )) --cpus-per-task=1 --output="$tmp/log/task-%A_%a.log" \
  "$sbatch_script" "$experiment") || fail "sbatch of the array refused"
array="${array%%;*}"
merge=$(sbatch --parsable --dependency="afterok:$array" --kill-on-invalid-dep=yes \
  --cpus-per-task=1 --output="$tmp/log/merge-%j.log" "$sbatch_script" --merge "$array") || fail "sbatch of the merge job refused"
merge="${merge%%;*}"
# Poll the merge job (the last to end: it waits for the array) every second: `sbatch --wait`
# backs off to 10-second polls and would add up to 20 s.
state() { scontrol -o show job "$merge" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | head -n 1; }
deadline=$(( $(date +%s) + job_timeout ))
while [[ "$(state)" =~ ^JobState=(PENDING|CONFIGURING|RUNNING|COMPLETING|SUSPENDED)$ ]]; do
  [ "$(date +%s)" -lt "$deadline" ] || fail "the array and its merge job did not finish within $job_timeout s (SLURM_TEST_TIMEOUT)"
  sleep 1
done

# Every array task must have completed with exit code 0 (no accounting: ask slurmctld).
states="$(scontrol -o show job "$array" | grep -o 'ArrayTaskId=[0-9]*\|JobState=[A-Z_]*\|ExitCode=[0-9:]*' | tr '\n' ' ')"
tasks_ok="$(scontrol -o show job "$array" | grep -c 'JobState=COMPLETED .*ExitCode=0:0' || true)"
[ "$tasks_ok" -eq "$shards" ] || fail "$tasks_ok of $shards array tasks completed with exit code 0: $states"
scontrol -o show job "$merge" | grep -q 'JobState=COMPLETED .*ExitCode=0:0' ||
  fail "the merge job did not complete with exit code 0: $(state) (log: $tmp/log/merge-$merge.log)"
made=( "$tmp/shards/$array/$name"/shard-*-of-"$shards" )
[ "${#made[@]}" -eq "$shards" ] && [ -d "${made[0]}" ] || fail "expected $shards shard folders in $tmp/shards/$array/$name, found ${#made[@]}"

say "compare the merged rows with the unsharded run's"
"$bin" compare "$tmp/reference/$name" "$tmp/merged/$name" || fail "merged rows differ from the unsharded run's"
ok=1
say "passed: $shards array tasks, merged, same rows as unsharded"
