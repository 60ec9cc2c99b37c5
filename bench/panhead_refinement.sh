#!/usr/bin/env bash
# The panhead's refinement study (docs/verification.md): the fixed panhead in the open air,
# mean and standard deviation of each lift (N), the standard error of the bracket's mean lift
# and the mean drag, on four geometrically similar meshes (every length of the mesh, the bodies'
# quadrilateral rings included, 1.25 times the next's: 1.25x coarser, the default, 1.25x and
# 1.25^2 x finer), three steps (1e-4, 5e-5, 2.5e-5 s) and three inner convergences, and the mean
# forces over the dynamic pressure at 300, 360 and 420 km/h.
# Usage: bench/panhead_refinement.sh [BUILD_DIR] [END_TIME_S] [STATISTICS_START_S]
#   ONLY=REGEX in the environment runs only the rows whose name matches (e.g. ONLY='mesh|default').
#   SLIP_BODIES=1 makes the strips and the bracket slip walls in every row (the no-slip default
#   against a wall without its numerical boundary layer; docs/verification.md).
set -euo pipefail
case "${SLIP_BODIES:-0}" in
  0|1) ;;
  *) echo "panhead_refinement.sh: SLIP_BODIES='$SLIP_BODIES' must be 0 or 1" >&2; exit 1 ;;
esac
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build}
end=${2:-0.2}
start=${3:-0.05}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
case_file="$here/data/cases/flow_panhead_open_360.yaml"
run() {  # name, overrides...
  local name=$1; shift
  if [ -n "${ONLY:-}" ] && ! [[ $name =~ $ONLY ]]; then return 0; fi
  ran=$((ran + 1))
  if [ "${SLIP_BODIES:-0}" = 1 ]; then
    set -- "$@" --set "flow.boundary.slip=[roof, strip_front, strip_rear, bracket]" --set "flow.boundary.wall=[]"
  fi
  local t0=$(date +%s.%N)
  "$build/apps/panto" flow "$case_file" --out "$out/$name" --quiet --set flow.output.fields_every_s=0 \
    --set flow.time.end_time_s="$end" --set flow.output.statistics_start_s="$start" "$@" >/dev/null
  local t1=$(date +%s.%N)
  python3 - "$out/$name/summary.json" "$name" "$t0" "$t1" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
p = j["panhead"]
q = 0.5 * j["reference"]["density_kg_m3"] * j["reference"]["velocity_mps"] ** 2
cells = j["mesh"]["cells"]
wall = float(sys.argv[4]) - float(sys.argv[3])
row = [sys.argv[2], str(cells), f"{j['end_time_s'] / j['steps']:.1e}"]
for part in ("strip_support", "bracket", "panhead"):
    l = p[f"lift_{part}_n"]
    row += [f"{l['mean']:.1f}", f"{l['std']:.1f}"]
    if part == "bracket":
        row += [f"{l['mean_std_error']:.1f}"]
row += [f"{p['drag_panhead_n']['mean']:.1f}", f"{p['drag_panhead_n']['mean'] / q:.4f}",
        f"{p['lift_panhead_n']['mean'] / q:.4f}", f"{p['lift_strip_support_frequency_hz']:.0f}",
        f"{wall:.0f}"]
print("| " + " | ".join(row) + " |")
PY
}
echo "| run | cells | dt (s) | strip+support lift mean | std | bracket lift mean | std | its mean's std error | panhead lift mean | std | panhead drag mean (N) | drag / q (m^2) | lift / q (m^2) | strip lift peak (Hz) | wall (s) |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
m=flow.mesh.panhead
ran=0
run "mesh 1.25x coarser" --set $m.body_size_m=0.0075 --set $m.near_size_m=0.03125 --set $m.far_size_m=0.2375 \
  --set $m.ring_thickness_m=0.0125
run "default"
run "mesh 1.25x finer" --set $m.body_size_m=0.0048 --set $m.near_size_m=0.02 --set $m.far_size_m=0.152 \
  --set $m.ring_thickness_m=0.008
run "mesh 1.25^2 x finer" --set $m.body_size_m=0.00384 --set $m.near_size_m=0.016 --set $m.far_size_m=0.1216 \
  --set $m.ring_thickness_m=0.0064
run "dt 1e-4" --set flow.time.dt_s=1e-4
run "dt 2.5e-5" --set flow.time.dt_s=2.5e-5
run "inner stop at 0.1" --set flow.time.inner_tolerance=0.1
run "inner 3 x 8, stop at 0.01" --set flow.time.max_inner=3 --set flow.time.inner_tolerance=0.01
run "300 km/h" --set flow.freestream.velocity_mps=83.333
run "420 km/h" --set flow.freestream.velocity_mps=116.667
[ "$ran" -gt 0 ] || { echo "panhead_refinement.sh: ONLY='${ONLY:-}' matches no run name" >&2; exit 1; }
