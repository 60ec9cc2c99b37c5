#!/usr/bin/env bash
# Whole-calibration timings against issue 25's target: a calibration of 3 parameters to 4
# statistics at one speed with the lumped pantograph finishes in under 2 min on 2 cores.
# The calibration timed is data/calibration/two_speeds_no_wind.yaml's 360 km/h case alone
# (800 m, the static uplift, the top mass and the roof damping; CRS2 then Ceres), on 2
# threads and on 1; then the two-speed example as it ships. Each ROUNDS times (default 1);
# the machine should be otherwise quiet.
#
# Usage: bash bench/time_calibration.sh [ROUNDS]
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
rounds=${1:-1}
panto=$here/build/apps/panto
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
[ -x "$panto" ] || { echo "build first: bash scripts/build.sh" >&2; exit 1; }
export PANTO_REEXEC=0
# The one-speed calibration: the two-speed example without its 300 km/h case.
python3 - "$here/data/calibration/two_speeds_no_wind.yaml" "$out/one_speed.yaml" "$here" <<'PY'
import sys
text = open(sys.argv[1]).read().replace("../cases/", sys.argv[3] + "/data/cases/")
a = text.index("  - case:")
b = text.index("  - case:", a + 1)
open(sys.argv[2], "w").write(text[:a] + text[b:])
PY
sed -e 's|case: ../cases/|case: '"$here"'/data/cases/|' \
    "$here/data/calibration/two_speeds_no_wind.yaml" >"$out/two_speeds.yaml"

# shellcheck source=bench/timing.sh
. "$here/bench/timing.sh"
evaluations() { python3 -c "import json; d = json.load(open('$1/calibration.json')); print(d['evaluations']['total'], 'evaluations,', d['status'])"; }

for round in $(seq 1 "$rounds"); do
  for threads in 2 1; do
    rm -rf "$out/c$threads"
    t=$(seconds "$panto" calibrate "$out/one_speed.yaml" --out "$out/c$threads" --threads "$threads" -q --no-figures)
    echo "round $round: one speed, 3 parameters to 4 statistics, $threads thread(s): $t s ($(evaluations "$out/c$threads"); target < 120 s on 2 cores)"
  done
  rm -rf "$out/two"
  t=$(seconds "$panto" calibrate "$out/two_speeds.yaml" --out "$out/two" --threads 2 -q --no-figures)
  echo "round $round: two speeds, 3 parameters to 8 statistics, 2 threads: $t s ($(evaluations "$out/two"))"
done
