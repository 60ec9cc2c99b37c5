#!/usr/bin/env bash
# Whole-run timing of the surrogate-coupled passage against the quasi-steady one, side by side:
# the paper's 800 m tunnel passage at 360 km/h (data/cases/coupled_tunnel_360.yaml) with
# run.aero_model rom (the default surrogate, data/surrogates/default.h5) and quasi_steady,
# each ROUNDS times, interleaved; the integrator's own wall time (summary.json's passage) and
# the whole command's. Target (issue 23): the surrogate's passage in at most 0.2 s, 10^4 times
# faster than the full order's 35 min. With a campaign folder it also times `panto rom fit` of
# its snapshots (target: under 60 s on 2 cores).
#
# Usage: bash bench/time_rom_passage.sh [ROUNDS [CAMPAIGN_DIR]]
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
rounds=${1:-5}
campaign=${2:-}
panto=$here/build/apps/panto
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
[ -x "$panto" ] || { echo "build first: bash scripts/build.sh" >&2; exit 1; }
for r in $(seq 1 "$rounds"); do
  for model in rom quasi_steady; do
    start=$(date +%s.%N)
    "$panto" run "$here/data/cases/coupled_tunnel_360.yaml" --quiet --out "$out/$model" \
      --set run.aero_model=$model --set output.figures=false >/dev/null 2>&1
    end=$(date +%s.%N)
    python3 - "$out/$model/summary.json" "$start" "$end" "$model" >>"$out/rows" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
print(sys.argv[4], s["wall_time_s"], float(sys.argv[3]) - float(sys.argv[2]),
      s["coupling"]["integrator_steps"])
PY
  done
done
python3 - "$out/rows" <<'PY'
import statistics, sys
rows = [l.split() for l in open(sys.argv[1])]
for model in ("rom", "quasi_steady"):
    r = [x for x in rows if x[0] == model]
    passage = [float(x[1]) for x in r]; whole = [float(x[2]) for x in r]
    print(f"{model:13s} passage {statistics.median(passage):.3f} s (median of {len(r)}: "
          f"{min(passage):.3f}-{max(passage):.3f}), whole command {statistics.median(whole):.2f} s, "
          f"{r[0][3]} integrator steps")
rom = statistics.median(float(x[1]) for x in rows if x[0] == "rom")
print(f"full order's 35 min / surrogate's passage: {35 * 60 / rom:.3g} (target >= 1e4); "
      f"surrogate <= 0.2 s: {'yes' if rom <= 0.2 else 'NO'}")
PY
if [ -n "$campaign" ]; then
  start=$(date +%s.%N)
  "$panto" rom fit "$campaign"/excite_*/snapshots.h5 --out "$out/fit.h5" >/dev/null 2>&1
  end=$(date +%s.%N)
  python3 -c "print(f'panto rom fit of {len(__import__(\"glob\").glob(\"$campaign/excite_*/snapshots.h5\"))} runs: {$end - $start:.1f} s (target < 60 s)')"
fi
