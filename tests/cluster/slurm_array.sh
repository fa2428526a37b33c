#!/usr/bin/env bash
# `orthorl sweep --emit-slurm` against a real Slurm on this machine (Debian's slurm-wlm and munge):
# the test starts munged, slurmctld and slurmd itself (one node: this host, CPUs = nproc; state,
# keys and logs in a temporary directory), submits a small CartPole DQN sweep as the emitted array,
# stops one task mid-run with the array's checkpoint signal, requeues it, waits for the array, and
# requires `orthorl report` on the result to equal, byte for byte, the report of the same sweep
# run locally at the same path. Everything it started is stopped on exit, failure included.
#
#   tests/cluster/slurm_array.sh ORTHORL_BINARY
#
# Exit status: 0 passed, 1 failed, 77 skipped (no Slurm or munge here, or not root: the reason is
# printed; CTest shows the test as skipped).
set -euo pipefail

orthorl="${1:?usage: slurm_array.sh ORTHORL_BINARY}"
orthorl="$(realpath "$orthorl")"

skip() { echo "SKIPPED: $*" >&2; exit 77; }
fail() { echo "FAILED: $*" >&2; exit 1; }
log() { echo "slurm test: $*" >&2; }

# Slurm's daemons run as root (SlurmUser=root) and munged as user munge.
for cmd in munged slurmctld slurmd sbatch scontrol scancel squeue sinfo setpriv; do
  command -v "$cmd" >/dev/null || skip "'$cmd' not found (install Debian's slurm-wlm and munge)"
done
[ "$(id -u)" -eq 0 ] || skip "needs root to start slurmd and munged as user munge"
getent passwd munge >/dev/null || skip "no user munge (install Debian's munge)"

# The grid: CartPole DQN, k none and 2, seeds 0 and 1; each run a few seconds, with evaluations
# often enough that a task is caught between its first evaluation and its last.
sweep_args=(sweep --preset cartpole-dqn --k none,2 --seeds 2 --steps 20000
  --set num_evals=10 --set test_envs=16 --quiet)

tmp="$(mktemp -d /tmp/orthorl-slurm.XXXXXX)"
chmod 755 "$tmp"  # munged (user munge) reaches its own directory inside
# Every process this test starts carries this mark in its environment (the daemons, and through
# sbatch the tasks), and slurmstepd, which clears its environment, holds its log files inside
# $tmp open: cleanup finds exactly those, by their pids.
export ORTHORL_SLURM_TEST="$tmp"
export SLURM_CONF="$tmp/slurm.conf"

marked_pids() {
  local found p
  found="$({ grep -lzxF "ORTHORL_SLURM_TEST=$tmp" /proc/[0-9]*/environ
    find /proc/[0-9]*/fd /proc/[0-9]*/cwd -maxdepth 1 -lname "$tmp/*"; } 2>/dev/null |
    cut -d/ -f3 | sort -u)" || true
  for p in $found; do
    # Not this shell, its subshell, nor the grep and find above (gone by now).
    [ "$p" = "$$" ] || [ "$p" = "$BASHPID" ] || [ ! -e "/proc/$p" ] || echo "$p"
  done
}

cleanup() {
  local status=$? pids n
  trap - EXIT
  if [ "$status" -ne 0 ] && [ "$status" -ne 77 ]; then
    [ -n "${job:-}" ] && { echo "--- the array's jobs" >&2; scontrol show job -o "$job" >&2 || true; }
    for f in "$tmp"/log/*.log "$tmp"/sweep*/slurm-*.out; do
      [ -f "$f" ] && { echo "--- $f (last 20 lines)" >&2; tail -n 20 "$f" >&2; }
    done
  fi
  # Slurm ends its own jobs first (KillWait=5), then every marked process goes.
  if [ -n "${job:-}" ]; then
    scancel "$job" 2>/dev/null || true
    for n in $(seq 100); do
      [ -z "$(squeue -h -j "$job" -t PD,R,CG,CF,S,RQ,RS,RH,SE 2>/dev/null)" ] && break
      sleep 0.1
    done
  fi
  for sig in TERM KILL; do
    pids="$(marked_pids)"
    [ -z "$pids" ] && break
    # shellcheck disable=SC2086
    kill -"$sig" $pids 2>/dev/null || true
    for n in $(seq 50); do
      [ -z "$(marked_pids)" ] && break
      sleep 0.1
    done
  done
  [ -n "$(marked_pids)" ] && echo "slurm test: processes left running: $(marked_pids)" >&2
  rm -rf "$tmp"
  exit "$status"
}
trap cleanup EXIT
trap 'exit 1' INT TERM

# wait_for SECONDS WHAT COMMAND...: polls COMMAND until it succeeds; fails naming WHAT.
wait_for() {
  local seconds="$1" what="$2" i
  shift 2
  for i in $(seq $((seconds * 10))); do
    "$@" && return 0
    sleep 0.1
  done
  fail "timed out after ${seconds} s waiting for $what"
}

# A TCP port nothing listens on (another Slurm may run here).
free_port() {
  local p
  while :; do
    p=$((20000 + RANDOM % 20000))
    (echo >"/dev/tcp/127.0.0.1/$p") 2>/dev/null || { echo "$p"; return; }
  done
}

# munge: its own key (1024 random bytes, mode 400, owner munge) in a private directory, and its
# socket in one that every user may enter (munged requires both).
mkdir -p "$tmp/munge" "$tmp/munge-run" "$tmp/log" "$tmp/state" "$tmp/spool"
head -c 1024 /dev/urandom >"$tmp/munge/munge.key"
chown munge:munge "$tmp/munge" "$tmp/munge-run" "$tmp/munge/munge.key"
chmod 700 "$tmp/munge"
chmod 755 "$tmp/munge-run"
chmod 400 "$tmp/munge/munge.key"
socket="$tmp/munge-run/munge.socket"
setpriv --reuid=munge --regid=munge --clear-groups \
  munged --foreground --key-file="$tmp/munge/munge.key" --socket="$socket" \
  --pid-file="$tmp/munge-run/munged.pid" --seed-file="$tmp/munge/munged.seed" \
  --log-file="$tmp/log/munged.log" >"$tmp/log/munged.out" 2>&1 &
wait_for 10 "munged's socket" test -S "$socket"

# Slurm: one node, this host, all its CPUs.
node="$(hostname -s)"
cat >"$SLURM_CONF" <<EOF
ClusterName=orthorltest
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$(free_port)
SlurmdPort=$(free_port)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
# cred_expire (default 120 s) is also how long a requeued job waits before it may start again.
AuthInfo=socket=$socket,cred_expire=5
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
SlurmdParameters=config_overrides
KillWait=5
# Many clusters do not requeue a job unless it asks to be (sbatch --requeue).
JobRequeue=0
NodeName=$node NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
slurmctld -D -f "$SLURM_CONF" >"$tmp/log/slurmctld.out" 2>&1 &
slurmd -D -f "$SLURM_CONF" >"$tmp/log/slurmd.out" 2>&1 &
node_idle() { [ "$(sinfo -h -n "$node" -o %T 2>/dev/null)" = idle ]; }
wait_for 30 "the node $node to be idle" node_idle
log "slurm is up (node $node, $(nproc) CPUs)"

# The same sweep, run locally without Slurm, at the path the array will use; its report is kept.
# A space and a % in its path: sbatch reads % in --output as a pattern.
sweep="$tmp/sweep 100%"
"$orthorl" "${sweep_args[@]}" --jobs 2 --out "$sweep" >"$tmp/log/local-sweep.log" 2>&1 ||
  fail "the local sweep failed: $(cat "$tmp/log/local-sweep.log")"
"$orthorl" report "$sweep" --no-plots >/dev/null 2>&1 || fail "orthorl report on the local sweep failed"
mkdir "$tmp/local-report"
cp "$sweep"/report.json "$sweep"/report.md "$sweep"/scores_rliable.json "$tmp/local-report/"
rm -rf "$sweep"
log "local sweep and report done"

# The array: emitted with a relative --out from one directory, submitted from another.
(cd "$tmp" && "$orthorl" "${sweep_args[@]}" --out "${sweep#"$tmp"/}" --emit-slurm >/dev/null) ||
  fail "sweep --emit-slurm failed"
tasks=$(wc -l <"$sweep/tasks.txt")
job=$(cd / && sbatch --parsable "$sweep/sweep.sbatch") || fail "sbatch refused $sweep/sweep.sbatch"
job="${job%%;*}"
log "submitted array job $job ($tasks tasks)"

# Task 0 mid-run: its first evaluations are written, its run not finished; then its checkpoint
# signal, as the array's own time-limit warning sends it (--signal=B:USR1: to the batch step).
run0="$(sed -n 1p "$sweep/tasks.txt" | sed -E "s/.*'--out' '([^']*)'.*/\1/")"
evaluated_twice() { [ -f "$run0/metrics.csv" ] && [ "$(wc -l <"$run0/metrics.csv")" -ge 3 ]; }
wait_for 60 "task 0 to log two evaluations in $run0" evaluated_twice
[ -f "$run0/summary.json" ] && fail "task 0 finished before it could be stopped mid-run"
# scancel signals the task, then reports "Job can not be altered now" for the array's pending
# tasks and retries 5 s later: it runs beside the test, which watches the task end, and is waited
# for before the requeue (its retry would stop the requeued task again).
scancel --batch --signal=USR1 "${job}_0" 2>"$tmp/log/scancel.err" &
scancel_pid=$!
state_of() { scontrol show job -o "$1" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | cut -d= -f2; }
task0_ended() { case "$(state_of "${job}_0")" in COMPLETED|FAILED|CANCELLED|TIMEOUT) ;; *) false ;; esac; }
wait_for 60 "task 0 to end after its checkpoint signal" task0_ended
# A run stopped by its signal exits 3: the task ends FAILED, with that exit code.
ended="$(scontrol show job -o "${job}_0" | grep -oE '(JobState|ExitCode)=[^ ]*' | tr '\n' ' ')"
[ "$ended" = "JobState=FAILED ExitCode=3:0 " ] ||
  fail "task 0 ended '$ended' after its signal, not 'JobState=FAILED ExitCode=3:0'"
[ -f "$run0/checkpoint/state.ckpt" ] || fail "task 0 was stopped but wrote no checkpoint"
[ -f "$run0/summary.json" ] && fail "task 0 finished instead of stopping at its signal"
rows_at_stop=$(($(wc -l <"$run0/metrics.csv") - 1))
[ "$rows_at_stop" -lt 10 ] || fail "task 0 logged every evaluation before it stopped"

wait "$scancel_pid" || true
# Requeued, it resumes from its checkpoint; then the whole array finishes.
scontrol requeue "${job}_0" || fail "scontrol requeue ${job}_0 was refused"
array_done() { [ -z "$(squeue -h -j "$job" -t PD,R,CG,CF,S,RQ,RS,RH,SE 2>/dev/null)" ]; }
wait_for 40 "the array $job to finish" array_done
for t in $(seq 0 $((tasks - 1))); do
  state="$(state_of "${job}_$t")"
  [ "$state" = COMPLETED ] || fail "array task $t ended $state, not COMPLETED"
done
while read -r line; do
  dir="$(echo "$line" | sed -E "s/.*'--out' '([^']*)'.*/\1/")"
  [ -f "$dir/summary.json" ] || fail "$dir has no summary.json after the array finished"
done <"$sweep/tasks.txt"
# Task 0's log holds both its lives (--open-mode=append).
log0="$sweep/slurm-${job}_0.out"
grep -q "stopped by signal" "$log0" || fail "$log0 lost the stop of task 0's first run"
grep -q "final eval return" "$log0" || fail "$log0 has not the end of task 0's resumed run"
log "array finished; task 0 stopped after $rows_at_stop of 10 evaluations and resumed"

# The report of the array's runs equals the local one, byte for byte.
"$orthorl" report "$sweep" --no-plots >/dev/null 2>&1 || fail "orthorl report on the array's sweep failed"
for f in report.json report.md scores_rliable.json; do
  cmp "$tmp/local-report/$f" "$sweep/$f" || fail "$f of the array differs from the local run's"
done
log "PASSED: the array's report equals the local run's (report.json, report.md, scores_rliable.json)"
