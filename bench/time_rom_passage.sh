#!/usr/bin/env bash
# Whole-run timing of the surrogate-coupled passage against the quasi-steady one, side by side:
# the paper's 800 m tunnel passage at 360 km/h (data/cases/coupled_tunnel_360.yaml) with
# run.aero_model rom (the default surrogate, data/surrogates/default.h5) and quasi_steady,
# each ROUNDS times, interleaved; the integrator's own wall time (summary.json's passage) and
# the whole command's. Target (issue 23): the surrogate's passage in at most 0.2 s, 10^4 times
# faster than the full order's 35 min. With a campaign folder it also times `panto rom fit` of
# its snapshots as scripts/train_default_rom.sh fits them (target: under 60 s on 2 cores).
#
# The surrogate's shedding lines (100-400 Hz) make CVODE's Adams method take 10-30 steps a
# period at orders 7-9, so its step count depends on the tolerance only weakly. The surrogate
# is also timed at the looser tolerances in LOOSE (rel_tol/abs_tol pairs), with how far its
# contact-force and displacement statistics move from the case's own 1e-8/1e-10.
#
# Usage: bash bench/time_rom_passage.sh [ROUNDS [CAMPAIGN_DIR]]   (LAGS=1 for a laminar campaign)
#        LOOSE="1e-6/1e-8 1e-4/1e-8" bash bench/time_rom_passage.sh   (the default LOOSE)
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
rounds=${1:-5}
campaign=${2:-}
panto=$here/build/apps/panto
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
[ -x "$panto" ] || { echo "build first: bash scripts/build.sh" >&2; exit 1; }
loose=${LOOSE:-1e-6/1e-8 1e-4/1e-8}
variants="rom quasi_steady"
for tol in $loose; do variants+=" rom@$tol"; done
for _ in $(seq 1 "$rounds"); do
  for variant in $variants; do
    model=${variant%@*}
    tolerances=()
    if [ "$variant" != "$model" ]; then
      tol=${variant#*@}
      tolerances=(--set "run.rel_tol=${tol%/*}" --set "run.abs_tol=${tol#*/}")
    fi
    dir="$out/${variant//[@\/]/_}"
    start=$(date +%s.%N)
    "$panto" run "$here/data/cases/coupled_tunnel_360.yaml" --quiet --out "$dir" \
      --set run.aero_model="$model" --set output.figures=false "${tolerances[@]}" >/dev/null 2>&1
    end=$(date +%s.%N)
    python3 - "$dir/summary.json" "$start" "$end" "$variant" >>"$out/rows" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
st = s["signals"]
print(sys.argv[4], s["wall_time_s"], float(sys.argv[3]) - float(sys.argv[2]),
      s["coupling"]["integrator_steps"], st["contact_force"]["mean"], st["contact_force"]["std"],
      st["contact_force"]["max"], st["strip_displacement"]["std"])
PY
  done
done
# shellcheck disable=SC2086  # the variants are whole words
python3 - "$out/rows" $variants <<'PY'
import statistics, sys
rows = [l.split() for l in open(sys.argv[1])]
reference = next(x for x in rows if x[0] == "rom")
for variant in sys.argv[2:]:
    r = [x for x in rows if x[0] == variant]
    passage = [float(x[1]) for x in r]; whole = [float(x[2]) for x in r]
    line = (f"{variant:20s} passage {statistics.median(passage):.3f} s (median of {len(r)}: "
            f"{min(passage):.3f}-{max(passage):.3f}), whole command {statistics.median(whole):.2f} s, "
            f"{r[0][3]} integrator steps")
    if variant.startswith("rom@"):
        moved = max(abs(float(a) / float(b) - 1) for a, b in zip(r[0][4:], reference[4:]))
        line += f"; contact force mean/std/max and displacement std within {moved:.1e} of rom's"
    print(line)
rom = statistics.median(float(x[1]) for x in rows if x[0] == "rom")
print(f"full order's 35 min / surrogate's passage: {35 * 60 / rom:.3g} (target >= 1e4); "
      f"surrogate <= 0.2 s: {'yes' if rom <= 0.2 else 'NO'}")
PY
if [ -n "$campaign" ]; then
  # The default surrogate's fit (scripts/train_default_rom.sh): the forced runs and, when the
  # campaign holds it, the coupled passage with its first 0.8 s left out; no lag (LAGS=1 for
  # a laminar campaign, as FLOW=laminar fits it).
  files=("$campaign"/excite_*/snapshots.h5)
  skips=()
  for _ in "${files[@]}"; do skips+=(0.02); done
  if [ -f "$campaign/coupled_open_360_long_a/snapshots.h5" ]; then
    files+=("$campaign/coupled_open_360_long_a/snapshots.h5")
    skips+=(0.8)
  fi
  start=$(date +%s.%N)
  "$panto" rom fit "${files[@]}" --skip "${skips[@]}" --lags "${LAGS:-0}" --out "$out/fit.h5" \
    >/dev/null 2>&1
  end=$(date +%s.%N)
  python3 -c "print(f'panto rom fit of ${#files[@]} runs: {$end - $start:.1f} s (target < 60 s)')"
fi
