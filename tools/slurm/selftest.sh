#!/usr/bin/env bash
# The end-to-end check of tools/slurm/run.sh on a one-node Slurm cluster on this machine. Not
# run by CI (it installs Debian's slurm-wlm and munge as root, writes /etc/slurm/slurm.conf
# and /etc/munge/munge.key, and starts munged, slurmctld and slurmd): run it by hand after
# changing run.sh, the sharding or the merge.
#
#   sudo tools/slurm/selftest.sh [path/to/wecstudy]     # default: target/release/wecstudy
#
# Three runs of run.sh on tools/slurm/selftest.toml (24 cells, 2 shards; ~2 minutes and
# ~1.5 CPU-minutes on a 2-core machine), each starting and stopping its own daemons:
#   1. pass:    one task killed after its third cell and requeued; it must resume from its
#               journal, the merge's DependencyNeverSatisfied must be seen by the polling and
#               cleared, and the merged results must equal a plain `wecstudy sweep` (CSV
#               matrices and summary byte for byte, every journal record, cells.parquet value
#               by value with tools/slurm/compare_cells.py);
#   2. badkey:  task 2 runs the study with an unknown key: run.sh must exit non-zero naming
#               shard 2 and the loader's error, with no merged results;
#   3. killed:  the killed task is not requeued: the same, naming shard 1; then
#               `wecstudy merge` by hand on what is left must refuse (a shard missing) and
#               write nothing.
# cells.parquet is read with pyarrow: from $PYTHON if it has it, else from a venv made in
# /tmp/wecstudy-slurm-venv (pip install pyarrow). Logs: /tmp/wecstudy-slurm-selftest/<run>.log,
# each run's folder beside it. Exit 0 only when all three hold.
set -uo pipefail

ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
BIN="$(realpath "${1:-$ROOT/target/release/wecstudy}")"
STUDY="$ROOT/tools/slurm/selftest.toml"
NAME=slurm_selftest
OUT=/tmp/wecstudy-slurm-selftest
[ -x "$BIN" ] || { echo "FAIL: no wecstudy binary at $BIN (cargo build --release first)" >&2; exit 1; }
[ "$(id -u)" = 0 ] || { echo "FAIL: run as root (installs packages, starts daemons)" >&2; exit 1; }

PYTHON="${PYTHON:-python3}"
if ! "$PYTHON" -c 'import pyarrow' 2>/dev/null; then
  PYTHON=/tmp/wecstudy-slurm-venv/bin/python
  if ! "$PYTHON" -c 'import pyarrow' 2>/dev/null; then
    python3 -m venv /tmp/wecstudy-slurm-venv 2>/dev/null || {
      DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends python3-venv >/dev/null
      python3 -m venv /tmp/wecstudy-slurm-venv
    }
    /tmp/wecstudy-slurm-venv/bin/pip install -q pyarrow \
      || { echo "FAIL: could not install pyarrow for the cells.parquet comparison" >&2; exit 1; }
  fi
fi

rm -rf "$OUT"; mkdir -p "$OUT"
passed=0; failed=0
check() { # check <what> <condition...>
  local what=$1; shift
  if "$@"; then echo "  ok: $what"; passed=$((passed + 1))
  else echo "  FAILED: $what"; failed=$((failed + 1)); fi
}
has() { grep -q -- "$2" "$OUT/$1.log"; }
no_merged() { # no merged file at all in the run's results folder (shard folders may stay)
  ! ls "$OUT/$1/slurm/results/$NAME"/{cells.parquet,aep.parquet,summary.md,*.csv} >/dev/null 2>&1
}
run() { # run <name> [VAR=value...]: run.sh with its own WORK, output in <name>.log
  local name=$1; shift
  echo "== $name: run.sh $*"
  env "$@" STUDY="$STUDY" SHARDS=2 WORK="$OUT/$name" PYTHON="$PYTHON" TIMEOUT=600 \
    bash "$ROOT/tools/slurm/run.sh" "$BIN" >"$OUT/$name.log" 2>&1
  local rc=$?
  echo "  run.sh exited $rc; last line: $(tail -n 1 "$OUT/$name.log")"
  return $rc
}

run pass; rc=$?
check "run.sh exits 0 and prints PASS" test "$rc" = 0 -a "$(tail -n 1 "$OUT/pass.log")" = "== PASS"
check "the polling saw DependencyNeverSatisfied and cleared it" \
  has pass "Reason=DependencyNeverSatisfied Dependency=afterok:[0-9]*_\*(failed)"
check "the merge job then completed" has pass "^merge job [0-9]*: JobState=COMPLETED ExitCode=0:0"
check "the requeued task resumed (computed fewer cells than its shard has)" \
  has pass "^its second attempt computed [0-9]* of 12 cells"
check "cells.parquet equal value by value (24 cells)" \
  has pass "^cells.parquet: 24 cells against 24, .* max |difference| 0, max relative 0"
check "every journal record equal" has pass "^identical: all 24 cell records"
grep -h "second attempt\|^cells.parquet\|DependencyNeverSatisfied" "$OUT/pass.log" | sed 's/^/    /'

run badkey FAIL_SHARD=2; rc=$?
check "a shard on a bad study key: run.sh exits non-zero" test "$rc" != 0
check "... naming the shard" has badkey "^FAIL: shard(s) 2 of 2 did not finish: merge job [0-9]* cancelled, no merged results written"
check "... and the loader's error" has badkey "unknown field \`no_such_key\`"
check "... with no merged results" no_merged badkey
no_bad_copy() { ! compgen -G "$ROOT/tools/slurm/.slurm-fail-*.toml" >/dev/null; }
check "... and no leftover bad study file" no_bad_copy

run killed REQUEUE=0; rc=$?
check "a killed task not requeued: run.sh exits non-zero" test "$rc" != 0
check "... naming the shard" has killed "^FAIL: shard(s) 1 of 2 did not finish: merge job [0-9]* cancelled, no merged results written"
check "... with no merged results" no_merged killed
( cd "$OUT/killed/slurm" && "$BIN" merge "$STUDY" ) >"$OUT/merge-by-hand.log" 2>&1; rc=$?
check "wecstudy merge by hand then refuses" test "$rc" != 0
check "... saying a shard is missing" grep -q "shard 1 of 2 is missing" "$OUT/merge-by-hand.log"
check "... and writes nothing" no_merged killed

# A cancelled task's slurmstepd can take a few seconds to exit (and be reaped) after run.sh.
for _ in $(seq 30); do
  leftover=$(for n in slurmctld slurmd slurmstepd munged; do pgrep -a -x "$n"; done | tr "\n" " ")
  [ -z "$leftover" ] && break
  sleep 0.5
done
check "no daemon left running 15 s after the last run${leftover:+ (left: $leftover)}" test -z "$leftover"
echo "selftest: $passed passed, $failed failed (logs in $OUT)"
[ "$failed" = 0 ]
