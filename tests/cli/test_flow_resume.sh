#!/usr/bin/env bash
# `panto flow` killed (SIGKILL) part-way and resumed with --resume gives the run directory of an
# uninterrupted run: forces.csv, steps.csv, the field snapshots and fields.pvd to the byte. A
# finished run leaves no checkpoint; --resume without one, with a case, or after a value in the
# case file was changed is refused, and one after only a comment was added resumes.
# Usage: test_flow_resume.sh PANTO
set -u
panto=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export PANTO_REEXEC=0
fail() { echo "FAIL: $*"; exit 1; }

# A channel whose flow develops from a uniform start: 150 steps, checkpoints every 10.
cat >"$work/channel.yaml" <<'YAML'
flow:
  mesh: {source: rectangle, rectangle: {length_m: 1.0, height_m: 0.2, cells_x: 100, cells_y: 20}}
  boundary: {inflow: [left], outflow: [right], wall: [bottom, top]}
  freestream: {velocity_mps: 30.0}
  time: {dt_s: 1.0e-4, end_time_s: 0.015, max_inner: 20, threads: 1}
  output: {checkpoint_every_s: 1.0e-3, fields_every_s: 5.0e-3}
YAML

"$panto" flow "$work/channel.yaml" --out "$work/whole" -q >"$work/whole.log" 2>&1 ||
  { cat "$work/whole.log"; fail "the uninterrupted run failed"; }
[ -e "$work/whole/checkpoint.h5" ] || [ -e "$work/whole/.partial" ] &&
  fail "a finished run left its checkpoint or staging folder"

# A run of the channel into DIR, killed (SIGKILL) once its first checkpoint is on disk.
run_and_kill() {
  "$panto" flow "$work/channel.yaml" --out "$1" -q >/dev/null 2>&1 &
  local pid=$!
  for _ in $(seq 1 1200); do
    [ -f "$1/.partial/checkpoint.h5" ] && break
    sleep 0.02
  done
  kill -9 "$pid" 2>/dev/null
  wait "$pid" 2>/dev/null
}

# Killed, then resumed.
run_and_kill "$work/cut"
[ -f "$work/cut/.partial/checkpoint.h5" ] || fail "the killed run left no checkpoint"
[ -f "$work/cut/summary.json" ] && fail "the killed run finished before it was killed"

"$panto" flow --resume "$work/cut" -q >"$work/resume.log" 2>&1 ||
  { cat "$work/resume.log"; fail "the resumed run failed"; }
from=$(python3 -c "import json; print(json.load(open('$work/cut/summary.json'))['resumed_from_s'])") ||
  fail "summary.json of the resumed run has no resumed_from_s"
for f in forces.csv steps.csv fields.pvd fields_0000.vtu fields_0001.vtu fields_0002.vtu \
  fields_0003.vtu; do
  cmp -s "$work/whole/$f" "$work/cut/$f" || fail "$f of the resumed run differs from the uninterrupted run's"
done
[ -e "$work/cut/.partial" ] && fail "the resumed run left its staging folder"
echo "ok: killed at t = $from s and resumed, forces.csv, steps.csv and the snapshots match to the byte"

# Killed again, then the case file edited: the checkpoint is not resumed against another case.
run_and_kill "$work/cut2"
cp "$work/channel.yaml" "$work/channel.orig"
sed -i 's/velocity_mps: 30.0/velocity_mps: 31.0/' "$work/channel.yaml"

# Refused: an edited case, nothing to resume, a case beside --resume, neither.
expect_refused() {
  local what=$1 message=$2
  shift 2
  out=$("$panto" "$@" 2>&1)
  rc=$?
  [ "$rc" -eq 2 ] || fail "$what: exit $rc, not 2"
  echo "$out" | grep -qF -- "$message" || fail "$what: no '$message' in: $out"
  echo "ok: $what: $(echo "$out" | head -1)"
}
expect_refused "resume against an edited case" \
  "flow.freestream.velocity_mps was 30 m/s when the checkpoint was written and is 31 m/s now" \
  flow --resume "$work/cut2"
# The same values under a comment: the run goes on as it would have.
{ echo "# the channel, commented after its checkpoint"; cat "$work/channel.orig"; } >"$work/channel.yaml"
"$panto" flow --resume "$work/cut2" -q >"$work/resume2.log" 2>&1 ||
  { cat "$work/resume2.log"; fail "the resume after a comment was added failed"; }
cmp -s "$work/whole/forces.csv" "$work/cut2/forces.csv" ||
  fail "forces.csv of the run resumed after a comment was added differs"
echo "ok: a comment added to the case after the checkpoint does not stop the resume"
cp "$work/channel.orig" "$work/channel.yaml"
expect_refused "resume a finished run" "no checkpoint.h5 there" flow --resume "$work/whole"
expect_refused "resume with a case" "give none" flow "$work/channel.yaml" --resume "$work/whole"
expect_refused "neither case nor resume" "give a case file, or --resume DIR" flow
expect_refused "negative interval" "flow.output.checkpoint_every_s" flow "$work/channel.yaml" \
  --set flow.output.checkpoint_every_s=-1
exit 0
