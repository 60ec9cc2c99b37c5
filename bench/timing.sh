# Shared by the whole-run timing scripts (sourced): `seconds COMMAND...` prints the wall time
# of one run of COMMAND in seconds; its output goes to $out/log, shown (and the script
# stopped) if it fails. The script sets $out, its scratch folder.
seconds() {
  local start end
  start=$(date +%s.%N)
  "$@" >"$out/log" 2>&1 || { cat "$out/log" >&2; exit 1; }
  end=$(date +%s.%N)
  python3 -c "print(f'{$end - $start:.2f}')"
}
