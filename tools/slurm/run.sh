#!/usr/bin/env bash
# A real Slurm run of the north-sea study, on a one-node cluster started on this machine:
# installs Debian's slurm-wlm and munge (root, apt), starts munged, slurmctld and slurmd
# (the node's real CPUs and memory, from `slurmd -C`), submits the study as a job array of
# `sweep --shard K/N --resume`, kills one array task with scancel and requeues it, chains
# `merge` with --dependency=afterok, and checks that the merged results equal a local run's
# bit for bit (CSV matrices, summary, every journal record, and cells.parquet value by value
# when $PYTHON has pyarrow). tools/slurm/selftest.sh runs it on a small study, also with a
# failing shard; tools/slurm/README.md says what each shows and what was measured.
#
#   sudo tools/slurm/run.sh [path/to/wecstudy]     # default: target/release/wecstudy
#
# Environment: SHARDS (default 4), STUDY (default studies/north_sea.toml), WORK (default
# /tmp/wecstudy-slurm; wiped at the start), PYTHON (default python3), TIMEOUT (seconds to
# wait for the array and for the merge, default 3600), FAIL_SHARD (a task index: that task
# runs a copy of the study with an unknown key, so it fails; the run must then end non-zero
# with no merged results), REQUEUE (default 1; 0 leaves the killed task cancelled, which
# must fail the same way). Exit 0 only when every check passed. Everything it starts is
# stopped at the end (by pid); the daemons' logs are in $WORK/daemons/.
set -euo pipefail

ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
BIN="$(realpath "${1:-$ROOT/target/release/wecstudy}")"
STUDY="$(realpath "${STUDY:-$ROOT/studies/north_sea.toml}")"
SHARDS="${SHARDS:-4}"
WORK="${WORK:-/tmp/wecstudy-slurm}"
PYTHON="${PYTHON:-python3}"
TIMEOUT="${TIMEOUT:-3600}"
FAIL_SHARD="${FAIL_SHARD:-}"
REQUEUE="${REQUEUE:-1}"
KILL_SHARD=1
NAME="$(sed -n 's/^name *= *"\(.*\)".*/\1/p' "$STUDY" | head -1)"
HOST="$(hostname -s)"

say() { printf '\n== %s\n' "$*"; }
fail() { printf 'FAIL: %s\n' "$*" >&2; exit 1; }
[ -x "$BIN" ] || fail "no wecstudy binary at $BIN (cargo build --release first)"
[ "$(id -u)" = 0 ] || fail "run as root (installs packages, starts daemons)"

say "install slurm-wlm and munge"
if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends slurm-wlm slurmctld slurmd munge >/dev/null
fi
slurmctld -V
[ -z "$FAIL_SHARD" ] || [ "$FAIL_SHARD" != "$KILL_SHARD" ] || fail "FAIL_SHARD must not be $KILL_SHARD (the task killed and requeued)"
[ -z "$FAIL_SHARD" ] || [ "$FAIL_SHARD" -le "$SHARDS" ] || fail "FAIL_SHARD=$FAIL_SHARD: there are $SHARDS shards"

# The node as slurmd sees it (CPUs, sockets, cores, RealMemory): a node declared with more
# than it has is drained as INVAL, with less it is reconfigured with a warning.
NODE="$(slurmd -C | head -1)"
case "$NODE" in NodeName=*) ;; *) fail "slurmd -C printed no node line: $NODE";; esac
say "configure a one-node cluster: $NODE"
PIDS=()
ARRAY=; MERGE=
cleanup() {
  # Jobs first: a task's slurmstepd outlives slurmd, so a run that fails mid-array would
  # leave its shards computing.
  if [ -n "$ARRAY$MERGE" ]; then
    scancel $ARRAY $MERGE 2>/dev/null || true
    for _ in $(seq 30); do [ -z "$(squeue -h 2>/dev/null)" ] && break; sleep 0.5; done
  fi
  for p in "${PIDS[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${PIDS[@]}"; do
    for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
  done
}
trap cleanup EXIT
rm -rf "$WORK"; mkdir -p "$WORK/local" "$WORK/slurm" "$WORK/daemons"
# A fresh controller state each run: a kept one would bring back the last run's jobs (a
# merge left pending by a failed run would run again) and its job ids.
rm -rf /var/spool/slurmctld /var/spool/slurmd
mkdir -p /etc/munge /run/munge /var/log/munge /var/lib/munge /var/spool/slurmctld /var/spool/slurmd /var/log/slurm
[ -s /etc/munge/munge.key ] || { dd if=/dev/urandom bs=1 count=1024 of=/etc/munge/munge.key 2>/dev/null; }
chown -R munge:munge /etc/munge /run/munge /var/log/munge /var/lib/munge
chmod 0700 /etc/munge; chmod 0400 /etc/munge/munge.key
cat > /etc/slurm/slurm.conf <<CONF
ClusterName=wecstudy
SlurmctldHost=$HOST
SlurmUser=root
AuthType=auth/munge
# A requeued job waits cred_expire + 1 s before it may start again (default 120 s: measured,
# the killed task restarted about 2.5 minutes after its requeue); 10 s is ample on one node.
AuthInfo=cred_expire=10
MpiDefault=none
MailProg=/bin/true
StateSaveLocation=/var/spool/slurmctld
SlurmdSpoolDir=/var/spool/slurmd
SlurmctldPidFile=/run/slurmctld.pid
SlurmdPidFile=/run/slurmd.pid
SlurmctldLogFile=/var/log/slurm/slurmctld.log
SlurmdLogFile=/var/log/slurm/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
ReturnToService=2
MinJobAge=600
KillWait=5
$NODE State=UNKNOWN
PartitionName=main Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
CONF
# No cgroup.conf: with proctrack/linuxproc and task/none slurmd needs none (22.05 has no
# `CgroupPlugin=disabled`), and a container may not let it mount cgroups.
rm -f /etc/slurm/cgroup.conf

say "start munged, slurmctld, slurmd"
# setpriv execs munged (no parent left that would outlive it or miss the kill).
setpriv --reuid=munge --regid=munge --init-groups /usr/sbin/munged --foreground \
  2>"$WORK/daemons/munged.log" & PIDS+=($!)
for _ in $(seq 50); do munge -n >/dev/null 2>&1 && break; sleep 0.2; done
munge -n | unmunge >/dev/null || fail "munge does not work (see $WORK/daemons/munged.log)"
slurmctld -D -c 2>"$WORK/daemons/slurmctld.log" & PIDS+=($!)
sleep 2
slurmd -D 2>"$WORK/daemons/slurmd.log" & PIDS+=($!)
for _ in $(seq 60); do
  sinfo -h -o '%T' 2>/dev/null | grep -q idle && break
  sleep 1
done
sinfo
sinfo -h -o '%T' | grep -q idle || fail "the node did not come up (see $WORK/daemons/)"

say "local reference run ($BIN sweep $STUDY)"
( cd "$WORK/local" && /usr/bin/time -f 'local run: %e s' "$BIN" sweep "$STUDY" --quiet ) \
  || fail "local run exited $?"

# The study each task runs: FAIL_SHARD's gets a copy with a key the study format does not
# have, so that task exits non-zero with the loader's error (a mistyped study, or a task that
# fails on its node); the copy keeps the study's folder so relative BEM paths still resolve.
BAD="$(dirname "$STUDY")/.slurm-fail-$$.toml"
if [ -n "$FAIL_SHARD" ]; then
  sed 's/^\[study\]$/[study]\nno_such_key = 1/' "$STUDY" > "$BAD"
  grep -q '^no_such_key' "$BAD" || fail "no [study] table in $STUDY"
fi
trap 'cleanup; rm -f "$BAD"' EXIT

say "submit the job array: $SHARDS shards, 1 CPU each, --resume, requeueable${FAIL_SHARD:+, task $FAIL_SHARD on a bad study}"
# --open-mode=append: a requeued task keeps the killed attempt's log above its own. No
# --quiet: off a terminal the sweep prints `wecstudy: N cells to run`, which shows how many
# cells a resumed attempt still had to compute.
cat > "$WORK/shard.sbatch" <<JOB
#!/bin/bash
#SBATCH --job-name=$NAME
#SBATCH --array=1-$SHARDS
#SBATCH --cpus-per-task=1
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --output=$WORK/slurm/shard-%a.log
cd $WORK/slurm
study=$STUDY
[ "\${SLURM_ARRAY_TASK_ID}" != "$FAIL_SHARD" ] || study=$BAD
srun $BIN sweep "\$study" --shard \${SLURM_ARRAY_TASK_ID}/$SHARDS --threads \${SLURM_CPUS_PER_TASK} --resume
JOB
ARRAY=$(sbatch --parsable "$WORK/shard.sbatch")
echo "array job $ARRAY"
MERGE=$(sbatch --parsable --dependency=afterok:$ARRAY --job-name=merge \
  --output="$WORK/slurm/merge-%j.log" --wrap "cd $WORK/slurm && $BIN merge $STUDY")
echo "merge job $MERGE (afterok:$ARRAY)"

# One field of `scontrol show job` (JobState, Reason, ExitCode, Dependency...), empty if gone.
field() { scontrol show job "$1" 2>/dev/null | grep -o "\b$2=[^ ]*" | head -1 | cut -d= -f2- || true; }

say "kill array task ${ARRAY}_$KILL_SHARD once it has journalled cells, then $( [ "$REQUEUE" = 1 ] && echo requeue it || echo leave it cancelled)"
T="${ARRAY}_$KILL_SHARD"
J="$WORK/slurm/results/$NAME/.shard-$KILL_SHARD-of-$SHARDS.staging/journal.tsv"
for _ in $(seq 600); do
  [ -f "$J" ] && [ "$(grep -c END "$J" || true)" -ge 3 ] && break
  case "$(field "$T" JobState)" in PENDING|RUNNING|CONFIGURING|"") ;; *) break;; esac
  sleep 0.5
done
[ -f "$J" ] && [ "$(field "$T" JobState)" = RUNNING ] \
  || fail "task $T ended or never journalled 3 cells before the kill (state $(field "$T" JobState); the study is too small to be killed mid-run: see $WORK/slurm/shard-$KILL_SHARD.log)"
scancel "$T"
for _ in $(seq 60); do
  [ -z "$(squeue -h -j "$T" -t R,CG -o %T 2>/dev/null)" ] && break
  sleep 0.5
done
KILLED_AT=$(grep -c END "$J" || true)
echo "task $T cancelled with $KILLED_AT cells in its journal: JobState=$(field "$T" JobState)"
if [ "$REQUEUE" = 1 ]; then
  scontrol requeue "$T"
  echo "requeued $T: JobState=$(field "$T" JobState) Restarts=$(field "$T" Restarts)"
fi
echo "merge job $MERGE: JobState=$(field "$MERGE" JobState) Reason=$(field "$MERGE" Reason)"

say "wait for the array"
for _ in $(seq "$TIMEOUT"); do
  [ -n "$(squeue -h -j "$ARRAY" 2>/dev/null)" ] || break
  sleep 1
done
[ -z "$(squeue -h -j "$ARRAY" 2>/dev/null)" ] || fail "the array $ARRAY still runs after ${TIMEOUT} s"
failed=
for t in $(seq 1 "$SHARDS"); do
  st=$(field "${ARRAY}_$t" JobState); code=$(field "${ARRAY}_$t" ExitCode)
  out="$WORK/slurm/results/$NAME/shard-$t-of-$SHARDS/cells.parquet"
  if [ "$st" = COMPLETED ] && [ -f "$out" ]; then
    echo "task ${ARRAY}_$t: COMPLETED; $(grep -h 'cells (' "$WORK/slurm/shard-$t.log" | tail -1)"
  else
    echo "task ${ARRAY}_$t: ${st:-gone} (exit ${code:-?}), ${out#"$WORK"/slurm/} $( [ -f "$out" ] && echo present || echo missing); its log ends:"
    tail -n 3 "$WORK/slurm/shard-$t.log" 2>/dev/null | sed 's/^/    /' || true
    failed="$failed $t"
  fi
done
if [ -n "$failed" ]; then
  # The merge would never start (its afterok cannot be met): cancel it rather than leave it.
  scancel "$MERGE" 2>/dev/null || true
  [ ! -e "$WORK/slurm/results/$NAME/cells.parquet" ] \
    || fail "shard(s)$failed failed, yet merged results exist in $WORK/slurm/results/$NAME"
  fail "shard(s)$failed of $SHARDS did not finish: merge job $MERGE cancelled, no merged results written"
fi

say "wait for the merge, polling its dependency reason"
# Measured with Slurm 22.05.8 (tools/slurm/selftest.sh): a cancelled task leaves the merge's
# afterok unsatisfiable (Reason=DependencyNeverSatisfied, Dependency=afterok:<array>_*(failed))
# even after the task is requeued and completes. So once every task has written its cells
# (checked above), the dependency is cleared by hand. Polled, not read once: slurmctld
# re-evaluates dependencies on its own schedule (right after the requeue the reason still
# read `Dependency`), so a single read can miss DependencyNeverSatisfied and wait the whole
# TIMEOUT. Every change of state or reason is printed with the seconds since polling began.
st=; cleared=; last=; t0=$SECONDS
for _ in $(seq "$TIMEOUT"); do
  st=$(field "$MERGE" JobState); reason=$(field "$MERGE" Reason)
  now="JobState=$st Reason=$reason Dependency=$(field "$MERGE" Dependency)"
  [ "$now" = "$last" ] || echo "  +$((SECONDS - t0)) s merge job $MERGE: $now"
  last=$now
  case "$st" in COMPLETED|FAILED|CANCELLED|TIMEOUT|NODE_FAIL|OUT_OF_MEMORY|"") break;; esac
  if [ -z "$cleared" ] && [ "$reason" = DependencyNeverSatisfied ]; then
    echo "  every shard finished: clearing the merge's dependency"
    scontrol update JobId="$MERGE" Dependency=
    cleared=1
  fi
  sleep 1
done
echo "merge job $MERGE: JobState=${st:-gone} ExitCode=$(field "$MERGE" ExitCode)"
if [ "$st" != COMPLETED ]; then
  cat "$WORK"/slurm/merge-*.log 2>/dev/null || true
  [ -n "$st" ] || fail "merge job $MERGE's record is gone (MinJobAge): its outcome is unknown"
  fail "merge job $MERGE ended ${st} (after ${TIMEOUT} s at most)"
fi
cat "$WORK"/slurm/merge-*.log

say "the killed task resumed from its journal"
grep -h "cells to run\|CANCELLED" "$WORK/slurm/shard-$KILL_SHARD.log" || true
TOTAL1=$(grep -c END "$WORK/slurm/results/$NAME/shard-$KILL_SHARD-of-$SHARDS/journal.tsv")
echo "shard $KILL_SHARD: $KILLED_AT cells journalled before the kill, $TOTAL1 at the end"
RUNS=$(grep -h "cells to run" "$WORK/slurm/shard-$KILL_SHARD.log" | grep -o '[0-9]*' | tr '\n' ' ')
set -- $RUNS
[ "$#" = 2 ] && [ "$2" -lt "$1" ] && [ "$2" -le $((TOTAL1 - KILLED_AT)) ] \
  || fail "shard $KILL_SHARD's second attempt did not resume (cells to run: $RUNS)"
echo "its second attempt computed $2 of $1 cells"

say "equality with the local run, bit for bit"
L="$WORK/local/results/$NAME"; S="$WORK/slurm/results/$NAME"
ok=1
for f in $(cd "$L" && ls *.csv); do
  if cmp -s "$L/$f" "$S/$f"; then echo "identical: $f"; else echo "DIFFERENT: $f"; ok=0; fi
done
# `merge` fits no radiation kernel, so its summary.md has no "## Radiation fit" section
# (measured: the only difference); the rest must match.
drop_fit() { awk '/^## Radiation fit/{skip=1; next} /^## /{skip=0} !skip' "$1" | sed -e :a -e '/^\n*$/{$d;N;ba' -e '}'; }
if cmp -s <(drop_fit "$L/summary.md") <(drop_fit "$S/summary.md"); then
  echo "identical: summary.md (but for the local run's Radiation fit section, which merge does not write)"
else
  echo "DIFFERENT: summary.md"; diff <(drop_fit "$L/summary.md") <(drop_fit "$S/summary.md") | head; ok=0
fi
# Every cell's record, with every number in shortest round-trip form (journal lines).
grep -h 'END' "$L/journal.tsv" | sort > "$WORK/local.cells"
cat "$S"/shard-*-of-"$SHARDS"/journal.tsv | grep -h 'END' | sort > "$WORK/slurm.cells"
if cmp -s "$WORK/local.cells" "$WORK/slurm.cells"; then
  echo "identical: all $(wc -l < "$WORK/local.cells") cell records (local journal = union of the shard journals)"
else
  echo "DIFFERENT: cell records"; diff "$WORK/local.cells" "$WORK/slurm.cells" | head; ok=0
fi
if "$PYTHON" -c 'import pyarrow' 2>/dev/null; then
  "$PYTHON" "$ROOT/tools/slurm/compare_cells.py" "$L/cells.parquet" "$S/cells.parquet" || ok=0
else
  echo "SKIPPED: cells.parquet value by value ($PYTHON has no pyarrow; set PYTHON)"
fi
[ "$ok" = 1 ] || fail "the Slurm results differ from the local run"
say "PASS"
