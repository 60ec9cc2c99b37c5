#!/usr/bin/env bash
# The flow solver's speed on a busy machine (issue 27), whole-run wall times of `panto flow`:
#
#   1. alone: panto's default (a passive OpenMP wait, set by panto) against OpenMP's own
#      default (threads spin at every barrier before sleeping: PANTO_REEXEC=0 with no wait
#      policy in the environment), interleaved, on the panhead (10 ms of flow) and on the
#      cylinder (5 ms); both medians reported;
#   2. beside two busy processes that this script starts and stops itself (shell loops, each
#      bounded by `timeout`): the panhead run, both ways, against its time alone.
#
# Targets: beside the two processes at most 3 times the time alone (ideal 2 on 2 cores; 20 with
# OpenMP's spinning default); alone, within 5 % of OpenMP's default.
# Usage: bench/busy_machine.sh [BUILD_DIR] [REPEATS]   (REPEATS, default 3, runs per figure)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build}
repeats=${2:-3}
panto=$build/apps/panto
[ -x "$panto" ] || { echo "busy_machine.sh: no $panto (build first)" >&2; exit 2; }
case "$repeats" in ''|*[!0-9]*|0) echo "busy_machine.sh: REPEATS = '$repeats': give a positive integer" >&2; exit 2;; esac
work=$(mktemp -d)
busy_pids=()
stop_busy() {
  for p in "${busy_pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${busy_pids[@]}"; do wait "$p" 2>/dev/null || true; done
  busy_pids=()
}
trap 'stop_busy; rm -rf "$work"' EXIT
unset OMP_WAIT_POLICY GOMP_SPINCOUNT OMP_NUM_THREADS PANTO_SET_WAIT_POLICY

panhead=(flow "$here/data/cases/flow_panhead_open_360.yaml" --quiet
         --set flow.time.end_time_s=0.01 --set flow.output.statistics_start_s=0.005
         --set flow.output.fields_every_s=0)
cylinder=(flow "$here/data/cases/flow_cylinder_2d2.yaml" --quiet
          --set flow.time.end_time_s=0.005 --set flow.output.statistics_start_s=0.002
          --set flow.output.fields_every_s=0)

# timed MODE ARGS...: wall seconds of one run; MODE panto (its default) or openmp (OpenMP's).
timed() {
  local mode=$1; shift
  local start end
  start=$(date +%s.%N)
  if [ "$mode" = openmp ]; then
    PANTO_REEXEC=0 "$panto" "$@" --out "$work/run" > /dev/null
  else
    "$panto" "$@" --out "$work/run" > /dev/null
  fi
  end=$(date +%s.%N)
  python3 -c "print(f'{$end - $start:.3f}')"
}

median() { python3 -c "import statistics, sys; print(f'{statistics.median(map(float, sys.argv[1:])):.3f}')" "$@"; }

# interleaved NAME ARGS...: REPEATS runs each way, alternating; prints the two medians.
interleaved() {
  local name=$1; shift
  local a=() b=()
  for _ in $(seq "$repeats"); do
    a+=("$(timed panto "$@")")
    b+=("$(timed openmp "$@")")
  done
  local ma mb
  ma=$(median "${a[@]}"); mb=$(median "${b[@]}")
  echo "$name alone: panto's default ${ma} s (${a[*]}), OpenMP's default ${mb} s (${b[*]}): $(python3 -c "print(f'{100 * ($ma / $mb - 1):+.1f} %')")" >&2
  echo "$ma $mb"
}

echo "panto: $("$panto" --version); threads: $(nproc) cores; $repeats runs per figure" >&2
read -r panhead_alone panhead_alone_openmp < <(interleaved panhead "${panhead[@]}")
read -r cylinder_alone cylinder_alone_openmp < <(interleaved cylinder "${cylinder[@]}")

# Two busy single-threaded processes, bounded so that a killed script leaves none behind.
for _ in 1 2; do
  timeout 1200 sh -c 'while :; do :; done' &
  busy_pids+=($!)
done
sleep 1
busy=() busy_openmp=()
for _ in $(seq "$repeats"); do
  busy+=("$(timed panto "${panhead[@]}")")
done
# OpenMP's spinning default is slow beside the busy processes: one run says how slow.
busy_openmp+=("$(timed openmp "${panhead[@]}")")
stop_busy

busy_median=$(median "${busy[@]}")
python3 - "$panhead_alone" "$busy_median" "${busy_openmp[0]}" "$panhead_alone_openmp" \
         "$cylinder_alone" "$cylinder_alone_openmp" "${busy[*]}" <<'PY'
import sys
alone, busy, busy_omp, alone_omp, cyl, cyl_omp = map(float, sys.argv[1:7])
ratio, ratio_omp = busy / alone, busy_omp / alone_omp
print(f"panhead beside two busy processes: panto's default {busy:.2f} s ({sys.argv[7]}), "
      f"{ratio:.2f} x its {alone:.2f} s alone (target <= 3, ideal 2)")
print(f"                                   OpenMP's default {busy_omp:.2f} s, {ratio_omp:.1f} x "
      f"its {alone_omp:.2f} s alone")
print(f"alone: panhead {100 * (alone / alone_omp - 1):+.1f} %, cylinder "
      f"{100 * (cyl / cyl_omp - 1):+.1f} % against OpenMP's default (target within 5 %)")
ok = ratio <= 3 and alone <= 1.05 * alone_omp and cyl <= 1.05 * cyl_omp
print("busy_machine:", "targets met" if ok else "TARGETS MISSED")
sys.exit(0 if ok else 1)
PY
