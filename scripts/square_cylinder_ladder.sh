#!/usr/bin/env bash
# The square cylinder at Re 21 400 (data/cases/flow_square_cylinder_re21400.yaml, Lyn et al.
# 1995) on three meshes and under a halved step: the case's own mesh (32 cells a side, 22 wall
# layers, 5 um first cells, 21 360 cells) and two coarser ones, every length scaled together
# (about 1.33 and 1.5 apart), each run over the case's 150 convective times with statistics
# over the last 100. Prints each run's Strouhal number, mean drag coefficient (with its
# batch-means standard error) and rms lift, and checks them against issue 28's targets:
#   - St in 0.125-0.145 and cd in 1.9-2.3 (URANS with one-equation closures; Lyn: 0.132, 2.1);
#   - between the two finest meshes run, St within 2 % and cd within 3 %;
#   - each run under a halved step against its own mesh's: the same tolerances.
# Exit 1 if a check fails or a check cannot be made for want of its runs.
#
# LEVELS picks the runs (default: all of "coarse medium case case_half"; a name with _half is
# that mesh with flow.time.dt_s halved). Runs already finished in OUT_DIR are kept, so the
# ladder can be run a level at a time, and a run that was stopped (killed, or the machine went
# down) continues from its last checkpoint (every 2 ms of flow, `panto flow --resume`) when the
# script is run again. One thread each (PANTO_ARGS may set flow.time.threads): about 23 min
# (coarse, 7 226 cells), 54 min (medium) and 2.1 h (the case's) on this machine, a halved step
# 1.3-2 times its mesh's (docs/verification.md, "The square cylinder").
#
# Usage: [LEVELS="coarse medium"] bash scripts/square_cylinder_ladder.sh [OUT_DIR [PANTO_ARGS...]]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-out/square_cylinder_ladder}
shift || true
panto=$here/build/apps/panto
[ -x "$panto" ] || { echo "build first: bash scripts/build.sh" >&2; exit 1; }
case_file=$here/data/cases/flow_square_cylinder_re21400.yaml
dt=2.5e-5  # the case's step
# mesh: cells a side, wall layers, first cell, corner cell, near size, far size (m)
declare -A meshes=(
  [coarse]="16 14 1e-5 2.5e-4 1.5e-3 1e-2"
  [medium]="24 18 7.1e-6 1.58e-4 1.1e-3 7.7e-3"
  [case]="32 22 5e-6 1e-4 8e-4 6e-3")
levels=${LEVELS:-coarse medium case case_half}
finished() { [ -f "$1/summary.json" ] && grep -q '"status": "success"' "$1/summary.json"; }
for level in $levels; do
  mesh=${level%_half}
  [ -n "${meshes[$mesh]:-}" ] || { echo "square_cylinder_ladder.sh: unknown level '$level'" >&2; exit 2; }
  step=$dt
  [ "$level" != "$mesh" ] && step=$(python3 -c "print($dt / 2)")
  if finished "$out/$level"; then echo "== $level: kept ($out/$level)" >&2; continue; fi
  if [ -f "$out/$level/.partial/checkpoint.h5" ]; then
    echo "== $level: resumed from its checkpoint" >&2
    "$panto" flow --resume "$out/$level"
    continue
  fi
  read -r side layers first corner near far <<<"${meshes[$mesh]}"
  echo "== $level: $side cells a side, $layers layers, first cell $first m, step $step s" >&2
  "$panto" flow "$case_file" --out "$out/$level" \
    --set flow.mesh.square.cells_side="$side" --set flow.mesh.square.layers="$layers" \
    --set flow.mesh.square.first_cell_m="$first" --set flow.mesh.square.corner_cell_m="$corner" \
    --set flow.mesh.square.near_size_m="$near" --set flow.mesh.square.far_size_m="$far" \
    --set flow.time.dt_s="$step" --set flow.output.fields_every_s=0 --set flow.time.threads=1 \
    --set flow.output.checkpoint_every_s=0.002 "$@"
done
python3 - "$out" <<'PY'
import json, os, sys
out = sys.argv[1]
order = ["coarse", "medium", "case"]
runs = {}
for name in order + [m + "_half" for m in order]:
    path = f"{out}/{name}/summary.json"
    if os.path.exists(path):
        runs[name] = json.load(open(path))
ok = bool(runs)
for name, r in runs.items():
    g = r["forces"]["cylinder"]
    st, cd, err = r["strouhal"], g["cd"]["mean"], g["cd"]["mean_std_error"]
    in_range = 0.125 <= st <= 0.145 and 1.9 <= cd <= 2.3
    ok &= in_range
    st_err = r.get("strouhal_std_error", float("nan"))  # absent in runs before it was added
    print(f"{name:12s} {r['mesh']['cells']:6d} cells, {r['steps']} steps "
          f"({r['steps_not_converged']} at max_inner), {r['wall_time_s']:.0f} s: "
          f"St {st:.4f} +- {st_err:.4f}, "
          f"cd {cd:.4f} +- {err:.4f}, cl rms {r['cl_rms']:.3f}; in 0.125-0.145 and 1.9-2.3: "
          f"{'pass' if in_range else 'FAIL'}")
def compare(label, a, b):
    global ok
    if a not in runs or b not in runs:
        print(f"{label}: not run ({a} and {b} needed): FAIL")
        ok = False
        return
    ra, rb = runs[a], runs[b]
    dst = abs(rb["strouhal"] / ra["strouhal"] - 1)
    dcd = abs(rb["forces"]["cylinder"]["cd"]["mean"] / ra["forces"]["cylinder"]["cd"]["mean"] - 1)
    passed = dst <= 0.02 and dcd <= 0.03
    ok &= passed
    print(f"{label}: St {100 * dst:.2f} % apart (at most 2 %), cd {100 * dcd:.2f} % "
          f"(at most 3 %): {'pass' if passed else 'FAIL'}")
meshes_run = [m for m in order if m in runs]
if len(meshes_run) >= 2:
    compare(f"meshes {meshes_run[-2]} and {meshes_run[-1]}", meshes_run[-2], meshes_run[-1])
else:
    print("two meshes: not run: FAIL")
    ok = False
halves = [m for m in order if m + "_half" in runs]
for m in halves:
    compare(f"{m} under a halved step", m, m + "_half")
if not halves:
    print("a halved step: not run: FAIL")
    ok = False
if not all(m in runs for m in order) or "case_half" not in runs:
    print("the issue's ladder (the three meshes and the case's mesh under a halved step) is "
          "not complete")
    ok = False
sys.exit(0 if ok else 1)
PY
