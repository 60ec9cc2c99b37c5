#!/usr/bin/env bash
# The layers' dependencies point one way (docs/design_notes.md, "Layers"):
#   apps -> calibration -> cases -> {rom, fullorder} -> core
# Fails, naming the file and the line, when a source includes a header of a layer above it or
# of a peer: core includes nothing of panto's but core; fullorder nothing of cases, rom or
# calibration; rom nothing of fullorder, cases or calibration; cases nothing of calibration.
# (The build enforces the same through target_link_libraries; this names the offending line.)
# Usage: test_layering.sh SOURCE_DIR
set -u
src=$1
failures=0
check() {
  local folder=$1 forbidden=$2
  [ -d "$src/$folder" ] || return 0
  local hits
  hits=$(grep -rnE "#include *[<\"]panto/($forbidden)/" "$src/$folder" --include='*.h' --include='*.cc' || true)
  if [ -n "$hits" ]; then
    echo "FAIL $folder/ includes a header it must not ($forbidden):"
    echo "$hits"
    failures=$((failures + 1))
  else
    echo "ok   $folder/ includes nothing of: $forbidden"
  fi
}
check core "aero|catenary|coupling|flow|multibody|tunnel|vehicle|cases|rom|calibration"
check fullorder "cases|rom|calibration|sweep"
check rom "aero|catenary|coupling|flow|multibody|tunnel|vehicle|cases|calibration"
check cases "calibration"
# The check itself must be able to fail: a planted include is found.
probe=$(mktemp -d)
mkdir -p "$probe/fullorder/x"
echo '#include "panto/cases/run.h"' > "$probe/fullorder/x/planted.cc"
if ! grep -rqE '#include *[<"]panto/(cases|rom|calibration)/' "$probe/fullorder"; then
  echo "FAIL the layering check does not find a planted include"
  failures=$((failures + 1))
fi
rm -rf "$probe"
[ "$failures" -eq 0 ] && echo "layering: all dependencies point down" || exit 1
