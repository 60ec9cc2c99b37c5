#!/usr/bin/env bash
# Whole-sweep timings against issue 24's targets:
#   - the 306-point example data/sweeps/speed_tunnel_area.yaml under the surrogate, on 2 threads:
#     under 60 s on 2 cores (the command's wall time, and summary.json's);
#   - the parallel efficiency of 2 threads and of 2 MPI ranks against 1, each at least 90 %,
#     T1 / (2 T2), on the whole map (SIZE=full, the default: about 6 minutes a round) or on a
#     54-point part of it (SIZE=part: the 18 speeds times 50, 70 and 90 m^2, where the fixed
#     costs of starting weigh more); beside it the machine's own ceiling, two independent
#     one-thread sweeps run side by side (T1 / T_side_by_side): what two cores give two
#     processes that share nothing.
# Each timing ROUNDS times (default 1); the machine should be otherwise quiet.
#
# Usage: bash bench/time_sweep.sh [ROUNDS [SIZE]]
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
rounds=${1:-1}
size=${2:-full}
panto=$here/build/apps/panto
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
[ -x "$panto" ] || { echo "build first: bash scripts/build.sh" >&2; exit 1; }
export PANTO_REEXEC=0
sed -e 's|case: ../cases/|case: '"$here"'/data/cases/|' \
    -e '/key: tunnel.area_m2/,$d' "$here/data/sweeps/speed_tunnel_area.yaml" >"$out/part.yaml"
cat >>"$out/part.yaml" <<'YAML'
  - key: tunnel.area_m2
    values: [50, 70, 90]
YAML
if [ "$size" = full ]; then
  sed -e 's|case: ../cases/|case: '"$here"'/data/cases/|' "$here/data/sweeps/speed_tunnel_area.yaml" >"$out/part.yaml"
fi
n_part=$(python3 -c "print(54 if '$size' != 'full' else 306)")

# shellcheck source=bench/timing.sh
. "$here/bench/timing.sh"

for r in $(seq 1 "$rounds"); do
  rm -rf "$out"/s*
  full=$(seconds "$panto" sweep "$here/data/sweeps/speed_tunnel_area.yaml" --out "$out/s306" -q --threads 2)
  points=$(python3 -c "import json; s=json.load(open('$out/s306/summary.json')); print(s['points']['ok'], s['wall_time_s'])")
  t1=$(seconds "$panto" sweep "$out/part.yaml" --out "$out/s1" -q --threads 1 --no-figures)
  if [ "$size" = full ]; then  # the 306 points on 2 threads are timed above
    t2=$full
    cp -r "$out/s306" "$out/s2"
  else
    t2=$(seconds "$panto" sweep "$out/part.yaml" --out "$out/s2" -q --threads 2 --no-figures)
  fi
  # The machine's own ceiling: two independent one-thread sweeps at once, each against alone.
  start=$(date +%s.%N)
  "$panto" sweep "$out/part.yaml" --out "$out/sa" -q --threads 1 --no-figures >/dev/null 2>&1 &
  "$panto" sweep "$out/part.yaml" --out "$out/sb" -q --threads 1 --no-figures >/dev/null 2>&1
  wait
  end=$(date +%s.%N)
  tp=$(python3 -c "print(f'{$end - $start:.2f}')")
  line="round $r: 306 points on 2 threads ${full} s (ok points, sweep's own wall time: $points); ${n_part} points: 1 thread ${t1} s, 2 threads ${t2} s, efficiency $(python3 -c "print(f'{$t1 / (2 * $t2) * 100:.1f}')") %; two 1-thread processes side by side ${tp} s each, the machine's ceiling $(python3 -c "print(f'{$t1 / $tp * 100:.1f}')") %"
  if command -v mpirun >/dev/null; then
    m1=$(seconds mpirun --allow-run-as-root -n 1 "$panto" sweep "$out/part.yaml" --out "$out/sm1" -q --threads 1 --no-figures)
    m2=$(seconds mpirun --allow-run-as-root -n 2 "$panto" sweep "$out/part.yaml" --out "$out/sm2" -q --threads 1 --no-figures)
    line+="; MPI: 1 rank ${m1} s, 2 ranks ${m2} s, efficiency $(python3 -c "print(f'{$m1 / (2 * $m2) * 100:.1f}')") %"
    cut -d, -f1-$(($(head -1 "$out/s2/sweep.csv" | tr ',' '\n' | wc -l) - 1)) "$out/s2/sweep.csv" >"$out/a"
    cut -d, -f1-$(($(head -1 "$out/sm2/sweep.csv" | tr ',' '\n' | wc -l) - 1)) "$out/sm2/sweep.csv" >"$out/b"
    cmp -s "$out/a" "$out/b" && line+=" (2 ranks' sweep.csv = 2 threads', wall time aside)" || line+=" (2 ranks' sweep.csv DIFFERS)"
  fi
  echo "$line"
done
echo "targets: 306 points under 60 s; efficiencies at least 90 %"
