#!/usr/bin/env bash
# Whole-run timing of the panhead in the open air at 360 km/h (data/cases/flow_panhead_open_360
# .yaml, 0.1 s of flow on the default mesh): wall seconds per simulated second on all cores
# (issue 5's target: at most 300, so that the paper's 8 s passage takes under 40 minutes).
# Usage: bench/time_flow_panhead.sh [BUILD_DIR] [--set key=value ...]
set -euo pipefail
source "$(dirname "$0")/timed_flow_run.sh"
timed_flow_run flow_panhead_open_360 "${1:-}" --set flow.output.fields_every_s=0 "${@:2}"
python3 - "$summary" "$start" "$end" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
wall = float(sys.argv[3]) - float(sys.argv[2])
t = j["end_time_s"]
print(f"cells {j['mesh']['cells']}, steps {j['steps']} (dt {t / j['steps']:.3g} s), "
      f"{j['inner_solver']}: {j['inner_iterations_mean']:.2f} Newton steps and "
      f"{j['krylov_iterations_mean']:.1f} GMRES vectors a step, threads {j['threads']}")
print(f"wall {wall:.1f} s for {t:.3g} s of flow: {wall / t:.0f} s per simulated second "
      f"(target 300)")
PY
