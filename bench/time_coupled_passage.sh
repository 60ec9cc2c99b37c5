#!/usr/bin/env bash
# Whole-run timing of the full-order coupled passage (aero_model: cfd) on 2 cores: the paper's
# tunnel case at 360 km/h, its flow Spalart-Allmaras with Spalding's wall function on 8 wall
# layers (7606 cells, flow step 5e-5 s, windows of 1e-4 s, tight IQN-ILS coupling). Target
# (issue 28): the 800 m passage in under 60 minutes. The laminar section of the earlier
# timings (7118 cells): --set coupling.flow_case=data/cases/flow_panhead_tunnel_360.yaml
#
# Usage: bash bench/time_coupled_passage.sh [DISTANCE_M [CASE [--set KEY=VALUE]...]]
#   DISTANCE_M  length of line run (default 800, the whole passage; a shorter run gives the
#               rate, and the projection to 800 m is printed). Below the train's length (76 m)
#               the tunnel passage is not defined, so a short run meets the open air instead
#               (run.inflow=open_air): the same flow, mesh and coupling, at the same cost.
#   CASE        default data/cases/coupled_tunnel_360.yaml
#   --set       passed to panto run, for example the laminar section above
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
distance=${1:-800}
case_file=${2:-$here/data/cases/coupled_tunnel_360.yaml}
panto=$here/build/apps/panto
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
[ -x "$panto" ] || { echo "build first: bash scripts/build.sh" >&2; exit 1; }
extra=()
if python3 -c "import sys; sys.exit(0 if float('$distance') < 76 else 1)"; then
  extra=(--set run.inflow=open_air)
  echo "note: $distance m is shorter than the train; the run meets the open air"
fi
start=$(date +%s.%N)
"$panto" run "$case_file" --quiet --out "$out/run" --set run.distance_m="$distance" \
  --set run.stats_skip_m=0 --set output.figures=false "${extra[@]}" "${@:3}" >"$out/log" 2>&1 ||
  { cat "$out/log"; exit 1; }
end=$(date +%s.%N)
python3 - "$out/run/summary.json" "$start" "$end" "$distance" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
wall = float(sys.argv[3]) - float(sys.argv[2])
distance = float(sys.argv[4])
k = s["coupling"]
print(f"case {s['case']}: {distance:g} m at {s['speed_kmh']:.0f} km/h ({s['duration_s']:.3f} s), "
      f"{k['flow_cells']} cells, flow step {k['flow_dt_s']:g} s, windows {k['window_s']:g} s")
print(f"wall {wall:.1f} s (passage {s['wall_time_s']:.1f} s after setup), {k['windows']} windows, "
      f"{k['windows_per_s']:.2f} windows/s, {k['mean_iterations']:.2f} iterations per window "
      f"(max {k['max_iterations']}, {k['windows_at_cap']} at the cap), {k['flow_steps']} flow steps")
# The flow's warm-up before t = 0 is paid once; the windows scale with the distance.
warmup = k["warmup_wall_s"]
per_m = (s["wall_time_s"] - warmup) / distance
print(f"warm-up {warmup:.1f} s, then {1e3 * (s['wall_time_s'] - warmup) / k['windows']:.1f} ms per window")
print(f"projected 800 m passage: {(warmup + per_m * 800) / 60:.1f} min (target 60 min)")
PY
