#!/usr/bin/env bash
# A real Slurm run of the north-sea study, on a one-node cluster started on this machine:
# installs Debian's slurm-wlm and munge (root, apt), starts munged, slurmctld and slurmd
# (2 CPUs), submits the study as a job array of `sweep --shard K/N --resume`, kills one
# array task with scancel and requeues it, chains `merge` with --dependency=afterok, and
# checks that the merged results equal a local run's bit for bit.
#
#   sudo tools/slurm/run.sh [path/to/wecstudy]     # default: target/release/wecstudy
#
# Environment: SHARDS (default 4), STUDY (default studies/north_sea.toml), WORK (default
# /tmp/wecstudy-slurm). Exit 0 only when every check passed. Everything it starts is
# stopped at the end (by pid).
set -euo pipefail

ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
BIN="$(realpath "${1:-$ROOT/target/release/wecstudy}")"
STUDY="$(realpath "${STUDY:-$ROOT/studies/north_sea.toml}")"
SHARDS="${SHARDS:-4}"
WORK="${WORK:-/tmp/wecstudy-slurm}"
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
  apt-get install -y -qq slurm-wlm munge >/dev/null
fi
slurmctld -V

say "configure a one-node cluster on $HOST (2 CPUs)"
PIDS=()
cleanup() {
  for p in "${PIDS[@]}"; do kill "$p" 2>/dev/null || true; done
}
trap cleanup EXIT
mkdir -p /etc/munge /run/munge /var/log/munge /var/lib/munge /var/spool/slurmctld /var/spool/slurmd /var/log/slurm
[ -s /etc/munge/munge.key ] || { dd if=/dev/urandom bs=1 count=1024 of=/etc/munge/munge.key 2>/dev/null; }
chown -R munge:munge /etc/munge /run/munge /var/log/munge /var/lib/munge
chmod 0700 /etc/munge; chmod 0400 /etc/munge/munge.key
cat > /etc/slurm/slurm.conf <<CONF
ClusterName=wecstudy
SlurmctldHost=$HOST
SlurmUser=root
AuthType=auth/munge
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
NodeName=$HOST CPUs=2 State=UNKNOWN
PartitionName=main Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
CONF
# No cgroup.conf: with proctrack/linuxproc and task/none slurmd needs none (22.05 has no
# `CgroupPlugin=disabled`), and a container may not let it mount cgroups.
rm -f /etc/slurm/cgroup.conf

say "start munged, slurmctld, slurmd"
runuser -u munge -- /usr/sbin/munged --foreground & PIDS+=($!)
for _ in $(seq 50); do munge -n >/dev/null 2>&1 && break; sleep 0.2; done
munge -n | unmunge >/dev/null || fail "munge does not work"
slurmctld -D -i & PIDS+=($!)
sleep 2
slurmd -D & PIDS+=($!)
for _ in $(seq 60); do
  sinfo -h -o '%T' 2>/dev/null | grep -q idle && break
  sleep 1
done
sinfo
sinfo -h -o '%T' | grep -q idle || fail "the node did not come up (see /var/log/slurm/)"

rm -rf "$WORK"; mkdir -p "$WORK/local" "$WORK/slurm"

say "local reference run ($BIN sweep $STUDY)"
( cd "$WORK/local" && /usr/bin/time -f 'local run: %e s' "$BIN" sweep "$STUDY" --quiet ) \
  || fail "local run exited $?"

say "submit the job array: $SHARDS shards, 1 CPU each, --resume, requeueable"
cat > "$WORK/shard.sbatch" <<JOB
#!/bin/bash
#SBATCH --job-name=$NAME
#SBATCH --array=1-$SHARDS
#SBATCH --cpus-per-task=1
#SBATCH --requeue
#SBATCH --output=$WORK/slurm/shard-%a-%j.log
cd $WORK/slurm
srun $BIN sweep $STUDY --shard \${SLURM_ARRAY_TASK_ID}/$SHARDS --threads \${SLURM_CPUS_PER_TASK} --resume --quiet
JOB
ARRAY=$(sbatch --parsable "$WORK/shard.sbatch")
echo "array job $ARRAY"
MERGE=$(sbatch --parsable --dependency=afterok:$ARRAY --job-name=merge \
  --output="$WORK/slurm/merge-%j.log" --wrap "cd $WORK/slurm && $BIN merge $STUDY")
echo "merge job $MERGE (afterok:$ARRAY)"

say "kill array task ${ARRAY}_1 once it has journalled cells, then requeue it"
J="$WORK/slurm/results/$NAME/.shard-1-of-$SHARDS.staging/journal.tsv"
for _ in $(seq 600); do
  [ -f "$J" ] && [ "$(grep -c END "$J" || true)" -ge 3 ] && break
  sleep 0.5
done
[ -f "$J" ] || fail "task 1 never started its journal"
scancel "${ARRAY}_1"
for _ in $(seq 60); do
  st=$(sacct -n -X -j "${ARRAY}_1" -o State 2>/dev/null | head -1 | tr -d ' ' || true)
  st=${st:-$(squeue -h -j "${ARRAY}_1" -o %T 2>/dev/null || true)}
  [ -z "$(squeue -h -j "${ARRAY}_1" -t R -o %T 2>/dev/null)" ] && break
  sleep 0.5
done
KILLED_AT=$(grep -c END "$J" || true)
echo "task ${ARRAY}_1 cancelled with $KILLED_AT cells in its journal"
scontrol show job "${ARRAY}_1" | grep -o 'JobState=[A-Z_]*' | head -1
scontrol requeue "${ARRAY}_1"
echo "requeued ${ARRAY}_1"
scontrol show job "${ARRAY}_1" | grep -o 'JobState=[A-Z_]*\|Restarts=[0-9]*' | head -2 | tr '\n' ' '; echo
# The merge waits for the array: a cancelled task left its dependency unsatisfiable; once the
# task is requeued it is re-evaluated.
scontrol show job "$MERGE" | grep -o 'JobState=[A-Z_]*\|Reason=[A-Za-z_]*' | tr '\n' ' '; echo

say "wait for the array, then for the merge"
# Measured with Slurm 22.05: a cancelled task leaves the merge's afterok unsatisfiable
# (Reason=DependencyNeverSatisfied, Dependency=afterok:<array>_*(failed)) even after the task
# is requeued and completes, and `scontrol update Dependency=afterok:<array>` does not re-arm
# it. So once every task has written its cells, the dependency is cleared by hand.
while [ -n "$(squeue -h -j "$ARRAY" 2>/dev/null)" ]; do sleep 2; done
for t in $(seq 1 "$SHARDS"); do
  [ -f "$WORK/slurm/results/$NAME/shard-$t-of-$SHARDS/cells.parquet" ] || fail "shard $t did not finish"
  grep -h "cells" "$WORK"/slurm/shard-$t-*.log | head -1
done
# Polled, not read once: slurmctld re-evaluates dependencies on its own schedule, so the
# reason can still be `Dependency` when the last task has just ended and turn into
# DependencyNeverSatisfied seconds later (read once, the loop below then waited its full hour).
st=
cleared=
for _ in $(seq 3600); do
  job=$(scontrol show job "$MERGE" 2>/dev/null || true)
  st=$(printf '%s\n' "$job" | grep -o 'JobState=[A-Z_]*' | cut -d= -f2 || true)
  reason=$(printf '%s\n' "$job" | grep -o 'Reason=[A-Za-z_]*' | cut -d= -f2 || true)
  case "$st" in COMPLETED|FAILED|CANCELLED|TIMEOUT|"") break;; esac
  if [ -z "$cleared" ] && [ "$reason" = DependencyNeverSatisfied ]; then
    echo "merge job $MERGE: Reason=$reason $(printf '%s\n' "$job" | grep -o 'Dependency=[^ ]*' || true)"
    echo "every shard finished: clearing the merge's dependency"
    scontrol update JobId="$MERGE" Dependency=
    cleared=1
  fi
  sleep 1
done
scontrol show job "$MERGE" 2>/dev/null | grep -o 'JobId=[0-9]*\|JobState=[A-Z_]*\|ExitCode=[0-9:]*' | tr '\n' ' ' || true; echo
[ "${st:-COMPLETED}" = COMPLETED ] || { cat "$WORK"/slurm/merge-*.log || true; fail "merge job ended $st"; }
cat "$WORK"/slurm/merge-*.log

say "the requeued task resumed from its journal"
grep -h "cells" "$WORK"/slurm/shard-1-*.log || true
TOTAL1=$(grep -c END "$WORK/slurm/results/$NAME/shard-1-of-$SHARDS/journal.tsv")
echo "shard 1: $KILLED_AT cells journalled before the kill, $TOTAL1 at the end"

say "equality with the local run, bit for bit"
L="$WORK/local/results/$NAME"; S="$WORK/slurm/results/$NAME"
ok=1
for f in $(cd "$L" && ls *.csv summary.md); do
  if cmp -s "$L/$f" "$S/$f"; then echo "identical: $f"; else echo "DIFFERENT: $f"; ok=0; fi
done
# Every cell's record, with every number in shortest round-trip form (journal lines).
grep -h 'END' "$L/journal.tsv" | sort > "$WORK/local.cells"
cat "$S"/shard-*-of-"$SHARDS"/journal.tsv | grep -h 'END' | sort > "$WORK/slurm.cells"
if cmp -s "$WORK/local.cells" "$WORK/slurm.cells"; then
  echo "identical: all $(wc -l < "$WORK/local.cells") cell records (local journal = union of the shard journals)"
else
  echo "DIFFERENT: cell records"; diff "$WORK/local.cells" "$WORK/slurm.cells" | head; ok=0
fi
[ "$ok" = 1 ] || fail "the Slurm results differ from the local run"
say "PASS"
