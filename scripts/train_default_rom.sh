#!/usr/bin/env bash
# Regenerates the default aerodynamic surrogate (data/surrogates/default.h5) from its training
# campaign: `panto excite` of the campaign's case at each training air speed (the panhead's
# flow under multisine motion, 0.5 s each), then `panto rom fit` over their snapshots, beside
# one full-order coupled passage in the open air at 360 km/h (200 m, 31-34 min on one thread),
# its first 80 m (the pantograph settling from its start) left out of the fit. Two runs at a
# time, one thread each (2 cores). Runs already finished in OUT_DIR are kept.
#
#   bash scripts/train_default_rom.sh [BUILD_DIR] [OUT_DIR] [SPEEDS...]
#
#   FLOW=sa_wall_function (the default): the coupled cases' own flow, Spalart-Allmaras with the
#     wall function (flow_panhead_open_360_sa_wall_function.yaml), for the forced runs
#     (data/campaign/excite_open_sa.yaml: the passages' motion, 0.1 m/s RMS per body) and the
#     coupled passage, at 70 85 105 110 115 120 125 140 160 m/s by default (the section's
#     bracket changes state between 120 and 125 m/s, and its lift dips at 105-110 m/s, where
#     the tunnel's air spends its time; docs/rom.md); fitted with no lag (--lags 0: with the
#     gap between strips and bracket an input, the lag runs to its bound and only stiffens the
#     surrogate). The fit goes to data/surrogates/default.h5.
#   FLOW=laminar: the laminar section (flow_panhead_open_360.yaml) and
#     data/campaign/excite_open.yaml (0.5 m/s RMS) at 70 85 115 140 160 m/s, one lag per
#     input; the fit goes to data/surrogates/laminar.h5, the earlier default.
#   Either way 100 m/s (360 km/h) has no forced run: the coupled passage is there. ROM_OUT=PATH
#   sends the fit elsewhere. Give each flow its own OUT_DIR: a finished run there is kept
#   whatever its flow.
#   PANTO=PATH: the panto binary (default BUILD_DIR/apps/panto).
set -euo pipefail
build=${1:-build}
out=${2:-out/campaign}
shift 2 || true
speeds=("$@")
panto=${PANTO:-$build/apps/panto}
[ -x "$panto" ] || { echo "train_default_rom.sh: no $panto (build first)" >&2; exit 2; }
flow=${FLOW:-sa_wall_function}
case $flow in
  sa_wall_function)
    flow_case=flow_panhead_open_360_sa_wall_function.yaml campaign=data/campaign/excite_open_sa.yaml
    rom_out=${ROM_OUT:-data/surrogates/default.h5} lags=0
    [ ${#speeds[@]} -gt 0 ] || speeds=(70 85 105 110 115 120 125 140 160) ;;
  laminar)
    flow_case=flow_panhead_open_360.yaml campaign=data/campaign/excite_open.yaml
    rom_out=${ROM_OUT:-data/surrogates/laminar.h5} lags=1
    [ ${#speeds[@]} -gt 0 ] || speeds=(70 85 115 140 160) ;;
  *) echo "train_default_rom.sh: FLOW=$flow: must be laminar or sa_wall_function" >&2; exit 2 ;;
esac
mkdir -p "$out"
run_one() {
  local u=$1
  "$panto" excite "$campaign" -q --out "$out/excite_$u" \
    --set run.speed_mps="$u" --set run.name="excite_open_$u" \
    --set coupling.flow_case="data/cases/$flow_case" \
    --set "coupling.flow_overrides=[flow.time.threads=1]" > "$out/excite_$u.log" 2>&1
  echo "excite at $u m/s: $(head -1 "$out/excite_$u.log")"
}
finished() { [ -f "$1/summary.json" ] && grep -q '"status": "success"' "$1/summary.json"; }
# The coupled passage (run A of docs/rom.md; run B, its twin with a 0.03 s flow warm-up, is the
# open-air check: COUPLED_B=1 runs it too), on the forced runs' flow (FLOW above).
coupled() {  # name, warm-up (s)
  local dir="$out/$1"
  if finished "$dir"; then echo "$1: kept ($dir)"; return 0; fi
  "$panto" run data/cases/coupled_open_360.yaml -q --out "$dir" --set run.distance_m=200 \
    --set run.stats_skip_m=80 --set coupling.warmup_s="$2" --set run.name="$1" \
    --set coupling.flow_case="data/cases/$flow_case" \
    --set "coupling.flow_overrides=[flow.time.threads=1]" > "$dir.log" 2>&1
  echo "$1: $(head -1 "$dir.log")"
}
# At most two runs at once: a new one starts as soon as either finishes.
slot() { while [ "$(jobs -rp | wc -l)" -ge 2 ]; do wait -n || true; done; }
coupled coupled_open_360_long_a 0.02 &
if [ "${COUPLED_B:-0}" = 1 ]; then slot; coupled coupled_open_360_long_b 0.03 & fi
for u in "${speeds[@]}"; do
  if finished "$out/excite_$u"; then
    echo "excite at $u m/s: kept ($out/excite_$u)"; continue
  fi
  slot
  run_one "$u" &
done
wait
for dir in "${speeds[@]/#/$out/excite_}" "$out/coupled_open_360_long_a"; do
  finished "$dir" || { echo "train_default_rom.sh: $dir did not finish (see $dir.log)" >&2; exit 1; }
done
snapshots=()
for u in "${speeds[@]}"; do snapshots+=("$out/excite_$u/snapshots.h5"); done
mkdir -p "$(dirname "$rom_out")"
skips=()
for u in "${speeds[@]}"; do skips+=(0.02); done  # the multisine's ramp
# The coupled passage's first 80 m at 100 m/s of air: 0.8 s.
"$panto" rom fit "${snapshots[@]}" "$out/coupled_open_360_long_a/snapshots.h5" --out "$rom_out" \
  --skip "${skips[@]}" 0.8 --lags "$lags"
