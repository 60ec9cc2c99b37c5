#!/usr/bin/env bash
# `panto sweep` from the command line: a sweep killed (SIGKILL) part-way and resumed gives the
# sweep.csv of an uninterrupted one; with mpirun, 2 ranks give the sweep.csv of 2 threads.
# Every column but the last (wall_time_s) is compared, to the byte.
# Usage: test_sweep.sh PANTO SOURCE_DIR [mpi]
set -u
panto=$1
src=$2
mode=${3:-resume}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export PANTO_REEXEC=0

# Twelve short open-air passages under the surrogate: 150 m each, a fraction of a second.
cat >"$work/sweep.yaml" <<YAML
sweep:
  case: $src/data/cases/open_air_360_quasi_steady.yaml
  aero_model: rom
  set:
    run.distance_m: 150
    output.figures: false
axes:
  - key: run.speed_mps
    from: 250
    to: 400
    count: 4
    unit: km/h
  - key: catenary.stiffness_max_n_per_m
    values: [6000, 7000, 8000]
YAML

columns() { cut -d, -f1-$(($(head -1 "$1" | tr ',' '\n' | wc -l) - 1)) "$1"; }

"$panto" sweep "$work/sweep.yaml" --out "$work/whole" --threads 2 --no-figures -q >"$work/whole.log" 2>&1 ||
  { echo "FAIL: the uninterrupted sweep failed"; cat "$work/whole.log"; exit 1; }

if [ "$mode" = mpi ]; then
  mpirun --allow-run-as-root --oversubscribe -n 2 "$panto" sweep "$work/sweep.yaml" --out "$work/mpi" \
    --threads 1 --no-figures -q >"$work/mpi.log" 2>&1 ||
    { echo "FAIL: the 2-rank sweep failed"; cat "$work/mpi.log"; exit 1; }
  grep -q '"transport": "2 MPI ranks"' "$work/mpi/summary.json" ||
    { echo "FAIL: summary.json does not say 2 MPI ranks"; grep transport "$work/mpi/summary.json"; exit 1; }
  if ! diff <(columns "$work/whole/sweep.csv") <(columns "$work/mpi/sweep.csv") >/dev/null; then
    echo "FAIL: 2 MPI ranks and 2 threads give different sweep.csv"; exit 1
  fi
  echo "ok: 2 MPI ranks give the sweep.csv of 2 threads ($(($(wc -l <"$work/mpi/sweep.csv") - 1)) rows)"
  exit 0
fi

# Kill the sweep (one thread) once three points are done, then resume it.
"$panto" sweep "$work/sweep.yaml" --out "$work/killed" --threads 1 --no-figures -q >/dev/null 2>&1 &
pid=$!
for _ in $(seq 1 600); do
  n=$(ls "$work/killed/points" 2>/dev/null | grep -c '^point_.*\.csv$')
  [ "$n" -ge 3 ] && break
  sleep 0.05
done
kill -9 "$pid" 2>/dev/null
wait "$pid" 2>/dev/null
done_before=$(ls "$work/killed/points" | grep -c '^point_.*\.csv$')
[ ! -e "$work/killed/summary.json" ] || { echo "FAIL: a killed sweep left a summary.json"; exit 1; }
if [ "$done_before" -ge 12 ]; then echo "FAIL: the sweep finished before it was killed"; exit 1; fi
"$panto" sweep --resume "$work/killed" --threads 1 --no-figures >"$work/resume.log" 2>&1 ||
  { echo "FAIL: --resume failed"; cat "$work/resume.log"; exit 1; }
grep -q "($done_before from before --resume)" "$work/resume.log" ||
  { echo "FAIL: the resumed sweep did not take the $done_before finished points"; cat "$work/resume.log"; exit 1; }
if ! diff <(columns "$work/whole/sweep.csv") <(columns "$work/killed/sweep.csv"); then
  echo "FAIL: the resumed sweep's sweep.csv differs from the uninterrupted one"; exit 1
fi
echo "ok: killed after $done_before of 12 points, resumed: the same sweep.csv"
