#!/usr/bin/env bash
# The default test suite under AddressSanitizer and UndefinedBehaviorSanitizer: a separate
# build in build-asan/ (RelWithDebInfo, -fsanitize=address,undefined, every UB report fatal),
# then the README's test command against it. Not in CI: the instrumented build and suite take
# about three times the plain ones; docs/verification.md has the last result.
# Usage: bash scripts/sanitize.sh [CTEST_ARGS...]   (e.g. -R Calibration)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
# Eigen allocates through its own aligned path when it sees AddressSanitizer, while libgmsh's
# Eigen code (not instrumented) frees with plain free(); gmsh's calls reach panto's instances of
# the same templates, so the two must agree: glibc's malloc is already 16-byte aligned.
flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
flags+=" -DEIGEN_MALLOC_ALREADY_ALIGNED=1"
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPANTO_BUILD_BENCH=OFF \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_C_FLAGS="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined"
cmake --build build-asan -j"$(nproc)"
# Leaks are reported too; OpenMPI's and gmsh's own allocations at exit are not panto's.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1"
export LSAN_OPTIONS="suppressions=$PWD/scripts/sanitize.supp:print_suppressions=0"
# OpenMPI unloads its plugins before exit, so their allocations have no library name to be
# suppressed by; keep them loaded.
export OMPI_MCA_mca_base_component_disable_dlclose=1
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# OpenMPI's libraries keep no frame pointers, so the fast unwinder stops at the first frame of
# an allocation made inside MPI_Init and the suppressions above cannot see the library: the
# 2-rank test unwinds every allocation in full (slower, so only there). Every block it then
# reports at exit was allocated inside OpenMPI (docs/verification.md).
status=0
ctest --test-dir build-asan -LE 'long|bitwise' -E 'cli.sweep_mpi' --output-on-failure \
  -j"$(nproc)" --timeout 3000 "$@" || status=1
if [ $# -eq 0 ]; then
  ASAN_OPTIONS="$ASAN_OPTIONS:fast_unwind_on_malloc=0:malloc_context_size=30" \
    ctest --test-dir build-asan -R 'cli.sweep_mpi' --output-on-failure --timeout 3000 || status=1
fi
exit $status
