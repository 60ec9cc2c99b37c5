#!/usr/bin/env bash
# The long-run scripts' choices, with a stand-in for panto that records each command and
# writes what a finished run leaves (summary.json, snapshots.h5): scripts/paper_full_order.sh
# and scripts/train_default_rom.sh must pass each coupled case the flow FLOW names (the case's
# own for sa_wall_function, the laminar section's otherwise), resume a run from its checkpoint,
# keep a finished one, report a failed one, refuse an unknown FLOW, JOBS or ONLY with one line
# and a non-zero exit, and send each flow's fit to its own surrogate (SA, the default:
# default.h5 with no lag; laminar: laminar.h5 with one).
# Usage: test_campaign_scripts.sh SOURCE_DIR
set -euo pipefail
src=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
ok() { echo "ok   $*"; }

# The stand-in: one line per call in $work/calls ("run NAME ARGS..."), and a finished run's
# files in the --out (or --resume) folder; STUB_FAIL=REGEX makes the matching folder's run fail.
stub=$work/panto
cat > "$stub" <<'STUB'
#!/usr/bin/env bash
calls=${STUB_CALLS:?}
out="" resume=""
args=("$@")
for ((i = 0; i < ${#args[@]}; i++)); do
  case ${args[i]} in
    --out) out=${args[i + 1]} ;;
    --resume) resume=${args[i + 1]} ;;
  esac
done
dir=${resume:-$out}
echo "$* " >> "$calls"
case $1 in
  run | excite)
    if [ -n "${STUB_FAIL:-}" ] && [[ $(basename "$dir") =~ $STUB_FAIL ]]; then
      echo "error: planted failure" >&2
      exit 1
    fi
    mkdir -p "$dir"
    echo '{"status": "success"}' > "$dir/summary.json"
    : > "$dir/snapshots.h5"
    echo "done" ;;
  report) : > "$out" ;;
esac
exit 0
STUB
chmod +x "$stub"
export PANTO=$stub STUB_CALLS=$work/calls
paper=$src/scripts/paper_full_order.sh
train=$src/scripts/train_default_rom.sh

# --- paper_full_order.sh, the default flow: the cases as they are, every row, the report.
out=$work/sa
bash "$paper" "$out" > "$work/sa.txt" 2>&1 || { cat "$work/sa.txt"; fail "default flow: exit $?"; }
n=$(grep -c '^run ' "$work/calls")
[ "$n" = 7 ] || fail "default flow: $n runs, want 7 (five coupled, known loads, no wind)"
grep '^run .*coupled_' "$work/calls" | grep -q 'flow_case' &&
  fail "default flow: a coupled case was given another flow case"
grep -q "^run .*coupled_open_360.yaml.*aero.prescribed_file=$out/coupled_open_360/timeseries.csv" \
  "$work/calls" || fail "known loads do not take the two-way run's time series"
grep -q "^report " "$work/calls" || fail "no report"
[ -f "$out/paper_comparison.md" ] || fail "no paper_comparison.md"
ok "paper_full_order.sh: seven runs on the cases' own flow, then the report"

# Run again: every finished run is kept, none rerun.
: > "$work/calls"
bash "$paper" "$out" > "$work/again.txt" 2>&1 || fail "second pass: exit $?"
grep -q '^run ' "$work/calls" && fail "second pass reran a finished run"
[ "$(grep -c 'finished before, kept' "$work/again.txt")" = 7 ] || fail "second pass kept fewer than 7"
ok "paper_full_order.sh: finished runs kept"

# FLOW=laminar: the open-air case takes the open laminar section, the tunnel cases the tunnel's;
# JOBS=2 pins each run to a core (taskset is util-linux, on every Debian).
: > "$work/calls"
FLOW=laminar JOBS=2 bash "$paper" "$work/lam" > "$work/lam.txt" 2>&1 ||
  { cat "$work/lam.txt"; fail "FLOW=laminar: exit $?"; }
grep -q "^run .*coupled_open_360.yaml .*coupling.flow_case=$src/data/cases/flow_panhead_open_360.yaml" \
  "$work/calls" || fail "FLOW=laminar: coupled_open_360 not on flow_panhead_open_360.yaml"
for name in coupled_tunnel_360 coupled_tunnel_360_vibration coupled_tunnel_420 coupled_tunnel_420_vibration; do
  grep -q "^run .*$name.yaml .*coupling.flow_case=$src/data/cases/flow_panhead_tunnel_360.yaml" \
    "$work/calls" || fail "FLOW=laminar: $name not on flow_panhead_tunnel_360.yaml"
done
for f in "$src"/data/cases/flow_panhead_open_360.yaml "$src"/data/cases/flow_panhead_tunnel_360.yaml; do
  [ -f "$f" ] || fail "FLOW=laminar names $f, which is not there"
done
ok "paper_full_order.sh FLOW=laminar JOBS=2: the laminar sections, open and tunnel"

# A checkpoint in a run's staging folder is resumed; a failed run is reported and fails the script.
: > "$work/calls"
mkdir -p "$work/res/coupled_tunnel_420/.partial"
: > "$work/res/coupled_tunnel_420/.partial/checkpoint.h5"
set +e
STUB_FAIL='^coupled_tunnel_360$' ONLY=coupled_tunnel bash "$paper" "$work/res" > "$work/res.txt" 2>&1
status=$?
set -e
grep -q "^run --resume $work/res/coupled_tunnel_420 " "$work/calls" || fail "checkpoint not resumed"
[ "$status" != 0 ] || fail "a failed run left the script's exit 0"
grep -q "coupled_tunnel_360: failed, see $work/res/coupled_tunnel_360.log" "$work/res.txt" ||
  fail "the failed run is not named"
grep -q 'open_360' "$work/calls" && fail "ONLY=coupled_tunnel ran an open-air case"
ok "paper_full_order.sh: resumes a checkpoint, names a failed run, ONLY selects"

# Bad settings: one line naming the setting, non-zero exit, nothing run.
expect_refusal() {  # label, expected text, command...
  local label=$1 text=$2
  shift 2
  : > "$work/calls"
  set +e
  "$@" > "$work/bad.txt" 2>&1
  local status=$?
  set -e
  [ "$status" != 0 ] || fail "$label: exit 0"
  [ "$(wc -l < "$work/bad.txt")" = 1 ] || { cat "$work/bad.txt"; fail "$label: not one line"; }
  grep -q -- "$text" "$work/bad.txt" || { cat "$work/bad.txt"; fail "$label: does not say '$text'"; }
  [ ! -s "$work/calls" ] || fail "$label: ran panto anyway"
  ok "$label: $(cat "$work/bad.txt")"
}
expect_refusal "paper FLOW=rans" "FLOW=rans" env FLOW=rans bash "$paper" "$work/x"
expect_refusal "paper JOBS=3" "JOBS=3" env JOBS=3 bash "$paper" "$work/x"
expect_refusal "paper ONLY=nothing" "ONLY='nothing'" env ONLY=nothing bash "$paper" "$work/x"
expect_refusal "train FLOW=rans" "FLOW=rans" env FLOW=rans bash "$train" build "$work/x"

# --- train_default_rom.sh (run from the source tree: its case paths are the repository's).
cd "$src"
: > "$work/calls"
ROM_OUT=$work/camp_sa/surrogate.h5 bash "$train" build "$work/camp_sa" 80 120 > "$work/camp_sa.txt" 2>&1 ||
  { cat "$work/camp_sa.txt"; fail "SA campaign: exit $?"; }
[ "$(grep -c '^excite data/campaign/excite_open_sa.yaml .*coupling.flow_case=data/cases/flow_panhead_open_360_sa_wall_function.yaml' "$work/calls")" = 2 ] ||
  fail "SA campaign: the two forced runs are not excite_open_sa.yaml on the SA wall-function flow"
grep -q '^run .*coupled_open_360.yaml.*coupling.flow_case=data/cases/flow_panhead_open_360_sa_wall_function.yaml' \
  "$work/calls" || fail "SA campaign: the coupled passage is not on the SA wall-function flow"
fit=$(grep '^rom fit ' "$work/calls") || fail "SA campaign: no fit"
[[ $fit == *"--out $work/camp_sa/surrogate.h5 "* ]] || fail "SA campaign's fit not to ROM_OUT: $fit"
[[ $fit == *"--lags 0"* ]] || fail "SA campaign's fit is not without lags: $fit"
[[ $fit == *"$work/camp_sa/excite_80/snapshots.h5 $work/camp_sa/excite_120/snapshots.h5 $work/camp_sa/coupled_open_360_long_a/snapshots.h5"* ]] ||
  fail "SA campaign's fit does not take the three runs: $fit"
[[ $fit == *"--skip 0.02 0.02 0.8"* ]] || fail "SA campaign's skips: $fit"
ok "train_default_rom.sh, the default flow: SA throughout, no lag, the fit to ROM_OUT"

: > "$work/calls"
FLOW=laminar bash "$train" build "$work/camp_lam" 80 > "$work/camp_lam.txt" 2>&1 || fail "laminar campaign: exit $?"
grep -q '^excite data/campaign/excite_open.yaml .*coupling.flow_case=data/cases/flow_panhead_open_360.yaml' "$work/calls" ||
  fail "laminar campaign: the forced run is not excite_open.yaml on the laminar section"
for f in data/campaign/excite_open.yaml data/campaign/excite_open_sa.yaml; do
  [ -f "$f" ] || fail "the campaign names $f, which is not there"
done
grep -q '^rom fit .*--out data/surrogates/laminar.h5 .*--lags 1' "$work/calls" ||
  fail "laminar campaign's fit is not laminar.h5 with one lag"
: > "$work/calls"
FLOW=laminar bash "$train" build "$work/camp_lam" 80 > "$work/camp_lam2.txt" 2>&1 || fail "laminar rerun: exit $?"
grep -qE '^(run|excite) ' "$work/calls" && fail "laminar rerun reran a finished run"
ok "train_default_rom.sh FLOW=laminar: to laminar.h5; finished runs kept"
# Without speeds each flow takes its own list: the SA section's adds 105-125 m/s. The default
# fit goes to the shipped file (the stand-in writes nothing there).
: > "$work/calls"
bash "$train" build "$work/camp_sa_default" > /dev/null 2>&1 || fail "SA default speeds: exit $?"
speeds=$(grep -o 'run.speed_mps=[0-9]*' "$work/calls" | cut -d= -f2 | sort -n | tr '\n' ' ')
[ "$speeds" = "70 85 105 110 115 120 125 140 160 " ] || fail "SA campaign's default speeds: $speeds"
grep -q '^rom fit .*--out data/surrogates/default.h5 ' "$work/calls" ||
  fail "the default campaign's fit is not the shipped default.h5"
ok "train_default_rom.sh: each flow its own default speeds"
echo "all campaign-script checks passed"
