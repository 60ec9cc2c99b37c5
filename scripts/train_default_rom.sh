#!/usr/bin/env bash
# Regenerates the default aerodynamic surrogate (data/surrogates/default.h5) from its training
# campaign: `panto excite` of data/campaign/excite_open.yaml at each training air speed (the
# panhead's flow under multisine motion, 0.5 s each), then `panto rom fit` over their
# snapshots. Two runs at a time, one thread each (2 cores).
#
#   bash scripts/train_default_rom.sh [BUILD_DIR] [OUT_DIR] [SPEEDS...]
#
# Default speeds 70 85 115 140 160 m/s: 250-580 km/h in the open air, and the 69-160 m/s of air
# that trains at 250-420 km/h meet in tunnels of 40-120 m2. 100 m/s (360 km/h) is left out on
# purpose: the checks against the full order run there (docs/rom.md).
set -euo pipefail
build=${1:-build}
out=${2:-out/campaign}
shift 2 || true
speeds=("$@")
[ ${#speeds[@]} -gt 0 ] || speeds=(70 85 115 140 160)
panto="$build/apps/panto"
[ -x "$panto" ] || { echo "train_default_rom.sh: no $panto (build first)" >&2; exit 2; }
mkdir -p "$out"
run_one() {
  local u=$1
  "$panto" excite data/campaign/excite_open.yaml -q --out "$out/excite_$u" \
    --set run.speed_mps="$u" --set run.name="excite_open_$u" \
    --set "coupling.flow_overrides=[flow.time.threads=1]" > "$out/excite_$u.log" 2>&1
  echo "excite at $u m/s: $(head -1 "$out/excite_$u.log")"
}
pids=()
for u in "${speeds[@]}"; do
  if [ -f "$out/excite_$u/summary.json" ] && grep -q '"status": "success"' "$out/excite_$u/summary.json"; then
    echo "excite at $u m/s: kept ($out/excite_$u)"; continue
  fi
  run_one "$u" &
  pids+=($!)
  if [ ${#pids[@]} -ge 2 ]; then wait "${pids[0]}"; pids=("${pids[@]:1}"); fi
done
wait
snapshots=()
for u in "${speeds[@]}"; do snapshots+=("$out/excite_$u/snapshots.h5"); done
rom_out=${ROM_OUT:-data/surrogates/default.h5}
mkdir -p "$(dirname "$rom_out")"
"$panto" rom fit "${snapshots[@]}" --out "$rom_out"
