#!/usr/bin/env bash
# panto chooses the OpenMP wait for the user (core/threads.h): without a choice of theirs the
# commands that can run the flow re-execute themselves with GOMP_SPINCOUNT=10000, which the OpenMP runtime then reports
# (OMP_DISPLAY_ENV=VERBOSE prints every runtime's settings as it starts); a choice of theirs is
# kept; and the effective parameters say which, with the thread count and where it came from.
# Usage: test_threads.sh PANTO SOURCE_DIR
set -u
panto=$1
src=$2
case_file=$src/data/cases/flow_cylinder_2d2.yaml
failures=0
fail() { echo "FAIL $1"; failures=$((failures + 1)); }
clean=(env -u OMP_WAIT_POLICY -u GOMP_SPINCOUNT -u KMP_BLOCKTIME -u PANTO_SET_WAIT_POLICY
       -u OMP_NUM_THREADS)

# One thread: panto's choice does not depend on what else runs (ctest runs tests side by side).
# A command that can run the flow (here `verify --list`, which runs nothing) re-executes; the
# others (`validate`) have no parallel loop to wait in and start once.
out=$("${clean[@]}" OMP_NUM_THREADS=1 OMP_DISPLAY_ENV=VERBOSE "$panto" verify --list 2>&1)
last=$(echo "$out" | grep "GOMP_SPINCOUNT = " | tail -n 1)
[ "$last" = "  GOMP_SPINCOUNT = '10000'" ] || fail "panto's default: the runtime reports '$last', not 10000"
echo "ok   default: the re-executed runtime spins $last"
out=$("${clean[@]}" OMP_NUM_THREADS=1 OMP_DISPLAY_ENV=VERBOSE "$panto" validate "$case_file" --quiet 2>&1)
[ "$(echo "$out" | grep -c "OPENMP DISPLAY ENVIRONMENT BEGIN")" = 1 ] ||
  fail "validate started the OpenMP runtime more than once (re-executed)"
echo "ok   validate starts once"

out=$("${clean[@]}" GOMP_SPINCOUNT=5000 OMP_DISPLAY_ENV=VERBOSE "$panto" validate "$case_file" --quiet 2>&1)
blocks=$(echo "$out" | grep -c "OPENMP DISPLAY ENVIRONMENT BEGIN")
last=$(echo "$out" | grep "GOMP_SPINCOUNT = " | tail -n 1)
[ "$blocks" = 1 ] && [ "$last" = "  GOMP_SPINCOUNT = '5000'" ] ||
  fail "the user's GOMP_SPINCOUNT=5000: $blocks runtimes started, the last reports '$last'"
echo "ok   the user's choice is kept: one runtime, $last"

out=$("${clean[@]}" "$panto" validate "$case_file")
echo "$out" | grep -q "^threads: [0-9]* (affinity mask\|^threads: [0-9]* (cgroup CPU quota" ||
  fail "no thread count with its source in: $(echo "$out" | grep '^threads')"
echo "$out" | grep -q "OpenMP wait: .* (panto's default: " ||
  fail "no wait policy in: $(echo "$out" | grep '^threads')"
out=$("${clean[@]}" OMP_NUM_THREADS=1 OMP_WAIT_POLICY=active "$panto" validate "$case_file")
echo "$out" | grep -q "^threads: 1 (OMP_NUM_THREADS); OpenMP wait: OMP_WAIT_POLICY=active (yours)" ||
  fail "OMP_NUM_THREADS=1 OMP_WAIT_POLICY=active reported as: $(echo "$out" | grep '^threads')"
out=$("${clean[@]}" "$panto" validate "$case_file" --set flow.time.threads=3)
echo "$out" | grep -q "^threads: 3 (flow.time.threads)" ||
  fail "flow.time.threads=3 reported as: $(echo "$out" | grep '^threads')"
echo "ok   the effective parameters say the threads and the wait"
[ "$failures" -eq 0 ] || exit 1
