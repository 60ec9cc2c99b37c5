#!/usr/bin/env bash
# The paper's seven cases with the full-order solver (run.aero_model: cfd), and panto report of
# them beside Tables 1-5: docs/paper_comparison.md's "full-order rows".
#
#   Table 1 (open air, 360 km/h): the two-way coupled run (coupled_open_360), the same
#     pantograph with that run's lift fed back as known loads (aero_model: prescribed), and no
#     wind loads (open_air_360_no_wind with the paper's 162.42 N static uplift);
#   Tables 2-5 (the 480 m, 70 m² tunnel): coupled_tunnel_{360,420}[_vibration].
#
# Usage: bash scripts/paper_full_order.sh [OUT]       (OUT default out/full_order)
#   ONLY=REGEX  run only the cases whose name matches (the report takes every finished one)
#   JOBS=2      two coupled runs at a time, each pinned to its own core with one flow thread
#               (JOBS=1, the default: one at a time on every core).
#   FLOW=laminar  the laminar section (flow_panhead_{open,tunnel}_360.yaml) in place of the
#               cases' Spalart-Allmaras with the wall function: the earlier rows of
#               docs/paper_comparison.md (FLOW=sa_wall_function, the default: the cases as
#               they are). Give each its own OUT: a run there is kept or resumed as it began.
#   PANTO=PATH  the panto binary (default build/apps/panto)
# A full-order run takes hours (bench/time_coupled_passage.sh times one). A case
# whose OUT/NAME/summary.json says success is not run again; one with a checkpoint is resumed
# (panto run --resume), so a killed script continues where it stopped.
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$here/out/full_order}
only=${ONLY:-.}
jobs=${JOBS:-1}
flow=${FLOW:-sa_wall_function}
panto=${PANTO:-$here/build/apps/panto}
cases=$here/data/cases
[ -x "$panto" ] || { echo "paper_full_order.sh: no $panto (build first: bash scripts/build.sh)" >&2; exit 1; }
[ "$jobs" = 1 ] || [ "$jobs" = 2 ] || { echo "paper_full_order.sh: JOBS=$jobs: must be 1 or 2" >&2; exit 1; }
case $flow in
  sa_wall_function) ;;
  laminar) ;;
  *) echo "paper_full_order.sh: FLOW=$flow: must be sa_wall_function or laminar" >&2; exit 1 ;;
esac
# The extra arguments of a coupled case's run: the laminar section replaces the case's flow.
flow_args() {
  [ "$flow" = laminar ] || return 0
  case $1 in
    coupled_open_360) echo "--set coupling.flow_case=$cases/flow_panhead_open_360.yaml" ;;
    *) echo "--set coupling.flow_case=$cases/flow_panhead_tunnel_360.yaml" ;;
  esac
}
mkdir -p "$out"

finished() { grep -q '"status": *"success"' "$1/summary.json" 2>/dev/null; }

# Runs one case into OUT/NAME (or resumes it), logging to OUT/NAME.log. $1 the name, $2 the
# core to pin to ("" for none), the rest extra arguments of panto run.
run_case() {
  local name=$1 core=$2
  shift 2
  local dir=$out/$name pin=()
  [ -n "$core" ] && pin=(taskset -c "$core")
  if finished "$dir"; then
    echo "$name: finished before, kept"
    return 0
  fi
  # An unfinished run keeps its checkpoint in its staging folder, a failed one beside its summary.
  local checkpoint=$dir/.partial/checkpoint.h5
  [ -f "$checkpoint" ] || checkpoint=$dir/checkpoint.h5
  if [ -f "$checkpoint" ]; then
    echo "$name: resuming from $checkpoint"
    "${pin[@]}" "$panto" run --resume "$dir" --quiet >>"$out/$name.log" 2>&1
  else
    echo "$name: running"
    "${pin[@]}" "$panto" run "$@" --quiet --out "$dir" >"$out/$name.log" 2>&1
  fi || { echo "$name: failed, see $out/$name.log" >&2; return 1; }
  echo "$name: done"
}

coupled=(coupled_open_360 coupled_tunnel_360 coupled_tunnel_360_vibration coupled_tunnel_420
         coupled_tunnel_420_vibration)
selected=()
for name in "${coupled[@]}"; do
  [[ $name =~ $only ]] && selected+=("$name")
done
matches=${#selected[@]}
for name in known_loads_360 no_wind_360; do [[ $name =~ $only ]] && matches=$((matches + 1)); done
[ "$matches" -gt 0 ] || { echo "paper_full_order.sh: ONLY='$only' matches no case name" >&2; exit 1; }

status=0
if [ "$jobs" = 1 ]; then
  for name in "${selected[@]}"; do
    # shellcheck disable=SC2046  # flow_args gives whole words
    run_case "$name" "" "$cases/$name.yaml" $(flow_args "$name") || status=1
  done
else
  # Two queues, one per core.
  for core in 0 1; do
    (
      export OMP_WAIT_POLICY=passive  # the other core's run is not this one's to spin for
      s=0
      for ((i = core; i < ${#selected[@]}; i += 2)); do
        # shellcheck disable=SC2046  # flow_args gives whole words
        run_case "${selected[i]}" "$core" "$cases/${selected[i]}.yaml" $(flow_args "${selected[i]}") || s=1
      done
      exit $s
    ) &
  done
  for core in 0 1; do wait -n || status=1; done
fi

# Table 1's other two rows: cheap (no flow), run whenever the two-way run has finished.
if finished "$out/coupled_open_360"; then
  if [[ known_loads_360 =~ $only ]]; then
    # The known loads are the two-way run's lift as written in its time series (every
    # run.output_dt_s), linear in between.
    run_case known_loads_360 "" "$cases/coupled_open_360.yaml" --set run.aero_model=prescribed \
      --set aero.prescribed_file="$out/coupled_open_360/timeseries.csv" || status=1
  fi
elif [[ known_loads_360 =~ $only ]]; then
  echo "known_loads_360: skipped, it needs $out/coupled_open_360 finished first" >&2
  status=1
fi
if [[ no_wind_360 =~ $only ]]; then
  run_case no_wind_360 "" "$cases/open_air_360_no_wind.yaml" --set run.stats_skip_m=20 \
    --set pantograph.static_uplift_n=162.42 || status=1
fi

dirs=()
for name in "${coupled[@]}" known_loads_360 no_wind_360; do
  finished "$out/$name" && dirs+=("$out/$name")
done
if [ ${#dirs[@]} -gt 0 ]; then
  "$panto" report "${dirs[@]}" --out "$out/paper_comparison.md" >/dev/null || status=1
  echo "report: $out/paper_comparison.md (${#dirs[@]} runs)"
fi
exit $status
