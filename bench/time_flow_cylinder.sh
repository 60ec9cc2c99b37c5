#!/usr/bin/env bash
# Whole-run timing of the Schäfer-Turek 2D-2 cylinder case over 80 convective times on the
# default mesh (issue 4's target: under 10 minutes on 2 cores), with the benchmark's figures.
# Usage: bench/time_flow_cylinder.sh [BUILD_DIR] [--set key=value ...]
set -euo pipefail
source "$(dirname "$0")/timed_flow_run.sh"
timed_flow_run flow_cylinder_2d2 "${1:-}" "${@:2}"
python3 - "$summary" "$start" "$end" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
f = j["forces"]["cylinder"]
wall = float(sys.argv[3]) - float(sys.argv[2])
print(f"cells {j['mesh']['cells']}, steps {j['steps']}, inner iterations mean {j['inner_iterations_mean']:.1f}, "
      f"threads {j['threads']}: wall {wall:.1f} s (target 600 s)")
print(f"cd_max {f['cd']['max']:.4f} [3.22, 3.24]; cl_max {f['cl']['max']:.4f} [0.99, 1.01]; "
      f"St {f['strouhal']:.4f} [0.295, 0.305] (Schäfer & Turek; docs/verification.md widens by 2 %)")
PY
