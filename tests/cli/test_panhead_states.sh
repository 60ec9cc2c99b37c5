#!/usr/bin/env bash
# scripts/panhead_states.py on synthetic panhead records whose states are known: a record that
# switches between a locked state (bracket lift 300 +- 400 N at 270 Hz, the rear strip at
# 270 Hz) and a slower one (bracket 100 +- 90 N, 150 Hz) must come out as those two states
# with their durations, shares and means; a record in one state must come out as one; a run
# directory that is not a finished panhead run is refused with one line and exit 2.
# Usage: test_panhead_states.sh SOURCE_DIR
set -euo pipefail
script=$1/scripts/panhead_states.py
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# make_run DIR SWITCHES: A from 0, B from 0.1 s, A again from 0.25 s when SWITCHES is 1.
make_run() {
  mkdir -p "$1"
  echo '{"status": "success", "statistics_start_s": 0.0}' > "$1/summary.json"
  python3 - "$1/forces.csv" "$2" <<'PY'
import math, random, sys
random.seed(1)
path, switches = sys.argv[1], sys.argv[2] == "1"
with open(path, "w") as f:
    f.write("time_s,strip_rear_fy_pressure_n_per_m,strip_rear_fy_viscous_n_per_m,"
            "lift_strip_support_n,drag_strip_support_n,lift_bracket_n,drag_bracket_n,"
            "lift_panhead_n,drag_panhead_n\n")
    for k in range(8000):
        t = k * 5e-5
        b = switches and 0.1 <= t < 0.25
        hz, mean, amp = (150, 100, 90) if b else (270, 300, 400)
        phase = 2 * math.pi * hz * t
        strip = -250 + 50 * math.sin(phase) + random.gauss(0, 5)
        bracket = mean + amp * math.sin(phase + 0.3) + random.gauss(0, 5)
        f.write(f"{t},{80 * math.sin(phase)},{0.5 * math.sin(phase)},{strip},600,"
                f"{bracket},400,{strip + bracket},1000\n")
PY
}

make_run "$work/two" 1
python3 "$script" "$work/two" --json "$work/two.json" > "$work/two.txt" || fail "two states: exit $?"
cat "$work/two.txt"
python3 - "$work/two.json" <<'PY' || fail "two states: wrong result"
import json, sys
r = json.load(open(sys.argv[1]))
s = r["states"]
assert set(s) == {"A", "B"}, s.keys()
near = lambda x, y, tol: abs(x - y) <= tol or sys.exit(f"{x} not within {tol} of {y}")
near(s["A"]["time_share"], 0.625, 1e-9)             # 10 of 16 windows of 25 ms
near(s["B"]["time_share"], 0.375, 1e-9)
near(s["A"]["bracket_lift_n"]["mean"], 300, 5)      # a sine's mean over whole windows
near(s["B"]["bracket_lift_n"]["mean"], 100, 5)
near(s["A"]["rear_strip_hz"], 270, 270 * 0.02)
near(s["B"]["rear_strip_hz"], 150, 150 * 0.02)
near(s["A"]["strip_support_lift_n"]["mean"], -250, 5)
e = [(x["state"], round(x["duration_s"], 6), x["cut_by_record_end"]) for x in r["episodes"]]
assert e == [("A", 0.1, True), ("B", 0.15, False), ("A", 0.15, True)], e
near(r["overall"]["bracket_lift_n"]["mean"], 0.625 * 300 + 0.375 * 100, 5)
PY

make_run "$work/one" 0
python3 "$script" "$work/one" > "$work/one.txt" || fail "one state: exit $?"
grep -q "one state" "$work/one.txt" || fail "one state: $(head -1 "$work/one.txt")"

# --mask-jumps: a step whose residual grew 1e5 times put a 2e4 N spike into the bracket's lift;
# masked, the lift's std is the sine's again (400 / sqrt(2) = 283 N; 5 N of noise).
make_run "$work/jump" 0
python3 - "$work/jump" <<'PY'
import sys
d = sys.argv[1]
lines = open(f"{d}/forces.csv").read().splitlines()
cols = lines[0].split(",")
b = cols.index("lift_bracket_n")
row = lines[4001].split(",")
row[b] = str(float(row[b]) + 2e4)
lines[4001] = ",".join(row)
open(f"{d}/forces.csv", "w").write("\n".join(lines) + "\n")
with open(f"{d}/steps.csv", "w") as f:
    f.write("time_s,residual_drop\n")
    for k in range(1, 8000):
        f.write(f"{k * 5e-5},{1e5 if k == 4000 else 0.5}\n")
PY
python3 "$script" "$work/jump" --json "$work/raw.json" > /dev/null || fail "jump: exit $?"
python3 "$script" "$work/jump" --mask-jumps 10 --json "$work/masked.json" > /dev/null ||
  fail "jump masked: exit $?"
python3 - "$work/raw.json" "$work/masked.json" <<'PY' || fail "--mask-jumps: wrong result"
import json, sys
raw, masked = (json.load(open(p)) for p in sys.argv[1:])
r, m = raw["overall"]["bracket_lift_n"]["std"], masked["overall"]["bracket_lift_n"]["std"]
assert r > 330 and abs(m - 400 / 2 ** 0.5) < 3, (r, m)
assert masked["masked_samples"] == 11, masked["masked_samples"]
PY

# Refusals: one line on stderr, exit 2.
refused() {  # label, arguments...
  local label=$1; shift
  set +e; python3 "$script" "$@" > /dev/null 2> "$work/err"; local rc=$?; set -e
  [ "$rc" -eq 2 ] && [ "$(wc -l < "$work/err")" -eq 1 ] || fail "$label: exit $rc, stderr: $(cat "$work/err")"
  echo "refused ($label): $(cat "$work/err")"
}
refused "no run" "$work/none"
refused "window too long" "$work/two" --window 1
refused "no steps.csv" "$work/two" --mask-jumps 10
sed -i 's/success/failed/' "$work/one/summary.json"
refused "failed run" "$work/one"
echo "panhead_states: ok"
