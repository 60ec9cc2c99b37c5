#!/usr/bin/env bash
# Regenerates the default aerodynamic surrogate (data/surrogates/default.h5) from its training
# campaign: `panto excite` of data/campaign/excite_open.yaml at each training air speed (the
# panhead's flow under multisine motion, 0.5 s each), then `panto rom fit` over their
# snapshots, beside one full-order coupled passage in the open air at 360 km/h (200 m, 34 min on
# one thread; the coupled flow's bracket sits in a high-lift state the forced runs do not visit,
# docs/rom.md), its first 80 m (the pantograph settling from its start) left out of the fit.
# Two runs at a time, one thread each (2 cores). Runs already finished in OUT_DIR are kept.
#
#   bash scripts/train_default_rom.sh [BUILD_DIR] [OUT_DIR] [SPEEDS...]
#
# Default speeds 70 85 115 140 160 m/s: 250-580 km/h in the open air, and the 69-160 m/s of air
# that trains at 250-420 km/h meet in tunnels of 40-120 m2. 100 m/s (360 km/h) is left out of
# the forced runs: the checks against the full order run there (docs/rom.md) on passages not
# used for training (COUPLED_B below, the tunnel's).
#
#   FLOW=laminar (the default): the laminar section (flow_panhead_open_360.yaml), the shipped
#     surrogate's training flow; FLOW=sa_wall_function: the coupled cases' own flow,
#     Spalart-Allmaras with the wall function (flow_panhead_open_360_sa_wall_function.yaml),
#     for both the forced runs and the coupled passage. Give each its own OUT_DIR: a finished
#     run there is kept whatever its flow. The fit goes to ROM_OUT: by default the shipped
#     data/surrogates/default.h5 for the laminar campaign, OUT_DIR/surrogate.h5 for the other,
#     so that an SA campaign never replaces the shipped surrogate unasked.
#   PANTO=PATH: the panto binary (default BUILD_DIR/apps/panto).
set -euo pipefail
build=${1:-build}
out=${2:-out/campaign}
shift 2 || true
speeds=("$@")
[ ${#speeds[@]} -gt 0 ] || speeds=(70 85 115 140 160)
panto=${PANTO:-$build/apps/panto}
[ -x "$panto" ] || { echo "train_default_rom.sh: no $panto (build first)" >&2; exit 2; }
flow=${FLOW:-laminar}
case $flow in
  laminar) flow_case=flow_panhead_open_360.yaml ;;
  sa_wall_function) flow_case=flow_panhead_open_360_sa_wall_function.yaml ;;
  *) echo "train_default_rom.sh: FLOW=$flow: must be laminar or sa_wall_function" >&2; exit 2 ;;
esac
mkdir -p "$out"
run_one() {
  local u=$1
  "$panto" excite data/campaign/excite_open.yaml -q --out "$out/excite_$u" \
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
if [ "$flow" = laminar ]; then rom_out=${ROM_OUT:-data/surrogates/default.h5}
else rom_out=${ROM_OUT:-$out/surrogate.h5}; fi
mkdir -p "$(dirname "$rom_out")"
skips=()
for u in "${speeds[@]}"; do skips+=(0.02); done  # the multisine's ramp
# The coupled passage's first 80 m at 100 m/s of air: 0.8 s.
"$panto" rom fit "${snapshots[@]}" "$out/coupled_open_360_long_a/snapshots.h5" --out "$rom_out" \
  --skip "${skips[@]}" 0.8
