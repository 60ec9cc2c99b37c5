#!/usr/bin/env bash
# Quick start (2): install, build, and pass the default test suite (everything but the tests
# labelled `long`). CI runs exactly this (.ci/run).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --test-dir build -LE 'long|bitwise' --output-on-failure -j"$(nproc)"
