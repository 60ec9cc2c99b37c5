# Sourced by the bench/time_flow_*.sh scripts: runs one data/cases flow case through
# `panto flow` in a temporary directory and times it.
# timed_flow_run CASE BUILD_DIR [--set key=value ...] sets summary (the run's summary.json),
# start and end (seconds since the epoch); the directory goes when the script exits.
timed_flow_run() {
  local case_name=$1 here
  here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
  local build=${2:-$here/build}
  shift 2
  flow_run_dir=$(mktemp -d)
  trap 'rm -rf "$flow_run_dir"' EXIT
  start=$(date +%s.%N)
  "$build/apps/panto" flow "$here/data/cases/$case_name.yaml" --out "$flow_run_dir/run" --quiet "$@"
  end=$(date +%s.%N)
  summary=$flow_run_dir/run/summary.json
}
