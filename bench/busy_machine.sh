#!/usr/bin/env bash
# The flow solver's speed on a busy machine (issue 27). panto sets the OpenMP wait unless the
# user chose one (core/threads.h): a brief spin (GOMP_SPINCOUNT=10000) when its threads find free
# cores, a passive wait when other processes hold them. Against OpenMP's own default (libgomp
# spins 300 000 rounds at every barrier before it sleeps), on 2 threads:
#
#   1. alone, the panhead and cylinder benchmarks (build/bench/bench_panto: one dual-time step
#      of the panhead section, one of the cylinder 2D-2 case, 2 threads) with GOMP_SPINCOUNT=10000
#      (panto's choice on free cores; the benchmark binary does not choose) and with OpenMP's
#      default, in turn, REPEATS rounds; the medians and their ratio;
#   2. the user's command of the issue, `panto flow data/cases/flow_panhead_open_360.yaml` over
#      10 ms (meshing included), alone and beside two busy processes that this script starts
#      and stops itself (shell loops, each bounded by `timeout`), panto choosing its wait; the
#      same beside them with OpenMP's default once.
#
# Targets: beside the two processes at most 3 times the time alone (ideal 2 on 2 cores);
# alone, within 5 % of OpenMP's default. Exit 1 when a target is missed.
# Usage: bench/busy_machine.sh [BUILD_DIR] [REPEATS]   (REPEATS, default 5)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build}
repeats=${2:-5}
panto=$build/apps/panto
bench=$build/bench/bench_panto
for b in "$panto" "$bench"; do
  [ -x "$b" ] || { echo "busy_machine.sh: no $b (build first)" >&2; exit 2; }
done
case "$repeats" in
  '' | *[!0-9]* | 0) echo "busy_machine.sh: REPEATS = '$repeats': give a positive integer" >&2; exit 2 ;;
esac
work=$(mktemp -d)
busy_pids=()
stop_busy() {
  for p in "${busy_pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${busy_pids[@]}"; do wait "$p" 2>/dev/null || true; done
  busy_pids=()
}
trap 'stop_busy; rm -rf "$work"' EXIT
unset OMP_WAIT_POLICY GOMP_SPINCOUNT KMP_BLOCKTIME OMP_NUM_THREADS PANTO_SET_WAIT_POLICY
panto_wait=(GOMP_SPINCOUNT=10000)  # panto's choice on free cores (the benchmark does not choose)
openmp_wait=(PANTO_REEXEC=0)      # panto leaves OpenMP's default alone

median() { python3 -c "import statistics, sys; print(f'{statistics.median(map(float, sys.argv[1:])):.4g}')" "$@"; }

# One benchmark's real time per step (ms) with the environment given.
step_ms() {
  local filter=$1; shift
  env "$@" "$bench" --benchmark_filter="$filter" --benchmark_format=csv 2>/dev/null |
    awk -F, '/^"BM_/ {print $3}'
}

echo "panto: $("$panto" --version); $(nproc) cores; $repeats rounds" >&2
echo "panto's choice now: $("$panto" validate "$here/data/cases/flow_panhead_open_360.yaml" | grep '^threads')" >&2
# Each round runs both ways back to back: the machine's speed drifts by more than 5 % over
# minutes, so the rounds' ratios (paired) say more than the ratio of the medians.
declare -A quiet
for name in FlowPanheadStep FlowDualTimeStep; do
  a=() b=()
  for _ in $(seq "$repeats"); do
    a+=("$(step_ms "BM_$name/2/" "${panto_wait[@]}")")
    b+=("$(step_ms "BM_$name/2/" "${openmp_wait[@]}")")
  done
  quiet[$name]="${a[*]};${b[*]}"
  echo "BM_$name/2 alone: panto's wait ${a[*]} ms, OpenMP's default ${b[*]} ms" >&2
done

panhead=(flow "$here/data/cases/flow_panhead_open_360.yaml" --quiet
         --set flow.time.end_time_s=0.01 --set flow.output.statistics_start_s=0.005
         --set flow.output.fields_every_s=0 --out "$work/run")
# Wall seconds of one `panto flow` run with the environment given.
timed() {
  local start end
  start=$(date +%s.%N)
  env "$@" "$panto" "${panhead[@]}" > /dev/null 2>&1
  end=$(date +%s.%N)
  python3 -c "print(f'{$end - $start:.3f}')"
}
alone=() alone_openmp=()
for _ in $(seq "$repeats"); do
  alone+=("$(timed X=panto)")
  alone_openmp+=("$(timed "${openmp_wait[@]}")")
done
echo "panto flow (panhead, 10 ms) alone: ${alone[*]} s; with OpenMP's default ${alone_openmp[*]} s" >&2

# Two busy single-threaded processes, bounded so that a killed script leaves none behind.
for _ in 1 2; do
  timeout 1800 sh -c 'while :; do :; done' &
  busy_pids+=($!)
done
sleep 1
echo "panto's choice beside them: $("$panto" validate "$here/data/cases/flow_panhead_open_360.yaml" | grep '^threads')" >&2
busy=()
for _ in $(seq "$repeats"); do busy+=("$(timed X=panto)"); done
busy_openmp=$(timed "${openmp_wait[@]}")
stop_busy
echo "panto flow beside two busy processes: ${busy[*]} s; with OpenMP's default $busy_openmp s" >&2

python3 - "${quiet[FlowPanheadStep]}" "${quiet[FlowDualTimeStep]}" "$(median "${alone[@]}")" \
         "$(median "${busy[@]}")" "$(median "${alone_openmp[@]}")" "$busy_openmp" <<'PY'
import statistics, sys
def paired(arg):
    a, b = ([float(x) for x in half.split()] for half in arg.split(";"))
    return statistics.median(a), statistics.median(b), statistics.median(x / y for x, y in zip(a, b))
(ph, ph_omp, ph_r), (cy, cy_omp, cy_r) = paired(sys.argv[1]), paired(sys.argv[2])
alone, busy, alone_omp, busy_omp = map(float, sys.argv[3:7])
ratio = busy / alone
for name, x, y, r in (("panhead", ph, ph_omp, ph_r), ("cylinder", cy, cy_omp, cy_r)):
    print(f"alone, {name} step: {x:.3f} ms against {y:.3f} ms with OpenMP's default (medians); "
          f"the rounds' ratios' median {100 * (r - 1):+.1f} % (target within 5 %)")
print(f"panto flow beside two busy processes: {busy:.2f} s, {ratio:.2f} x its {alone:.2f} s alone "
      f"(target <= 3, ideal 2); OpenMP's default {busy_omp:.1f} s, {busy_omp / alone_omp:.0f} x "
      f"its {alone_omp:.2f} s alone")
ok = ratio <= 3 and ph_r <= 1.05 and cy_r <= 1.05
print("busy_machine:", "targets met" if ok else "TARGETS MISSED")
sys.exit(0 if ok else 1)
PY
