#!/usr/bin/env bash
# Fuzzed case files through `panto validate`: seeded mutations of every example case (a value
# replaced by a hostile one, a line deleted, doubled or cut, a key misspelt, stray YAML
# punctuation, the file truncated), each run under a time limit. Every run must end with exit 0
# (the mutation left a valid case) or exit 2 with exactly one line on stderr that names a key,
# a file or a line; a crash (a signal, exit 1, anything else) or a hang fails the test.
# Usage: test_fuzz.sh PANTO SOURCE_DIR [MUTATIONS [SEED]]
set -u
panto=$1
src=$2
mutations=${3:-500}
RANDOM=${4:-20261217}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# A copy of data/, so that the mutants' relative paths (a flow case, a geometry) resolve.
cp -r "$src/data" "$work/data"
cases=()
for f in "$work"/data/cases/*.yaml; do cases+=("$f"); done
hostile=(0 -1 -0 1e308 -1e308 1e-320 1e400 .nan .inf -.inf abc '""' '[1, 2]' '{a: 1}' '[]' '{}'
         2147483648 -2147483649 0x10 '~' yes 1e-12 1e12 '"../x"' '/dev/zero' "'a: b'")
punctuation=(': ' '[' ']' '{' '}' '&a' '*a' '!!str ' '- ' '? ' '|' '>' '%' '@' '`' $'\t')

crashes=0 hangs=0 refused=0 valid=0 unnamed=0
for ((k = 0; k < mutations; k++)); do
  base=${cases[RANDOM % ${#cases[@]}]}
  name=$(basename "$base")
  mapfile -t lines <"$base"
  n=${#lines[@]}
  i=$((RANDOM % n))
  kind=$((RANDOM % 7))
  case $kind in
    0 | 1)  # a value replaced by a hostile one
      v=${hostile[RANDOM % ${#hostile[@]}]}
      if [[ ${lines[i]} == *:* ]]; then lines[i]="${lines[i]%%:*}: $v"; else lines[i]="$v"; fi ;;
    2) unset 'lines[i]' ;;                           # a line deleted
    3) lines=("${lines[@]:0:i+1}" "${lines[i]}" "${lines[@]:i+1}") ;;  # a line doubled
    4) lines[i]="${lines[i]}x" ;;                     # a key or value misspelt
    5) p=${punctuation[RANDOM % ${#punctuation[@]}]}  # stray punctuation
       c=$((RANDOM % (${#lines[i]} + 1)))
       lines[i]="${lines[i]:0:c}$p${lines[i]:c}" ;;
    6) lines=("${lines[@]:0:i}") ;;                   # the file cut short
  esac
  f="$work/data/cases/m${k}_$name"
  printf '%s\n' "${lines[@]}" >"$f"
  timeout 20 "$panto" validate "$f" -q >"$work/stdout" 2>"$work/stderr"
  rc=$?
  if [ "$rc" -eq 124 ]; then
    echo "HANG  mutation $k (kind $kind, line $((i + 1)) of $name): $f"
    hangs=$((hangs + 1))
  elif [ "$rc" -eq 0 ]; then
    valid=$((valid + 1))
  elif [ "$rc" -eq 2 ]; then
    refused=$((refused + 1))
    lines_err=$(wc -l <"$work/stderr")
    # Named: a key (dotted), a file (a path or .yaml/.csv) or a line (SOURCE:LINE).
    if [ "$lines_err" -ne 1 ] || ! grep -qE '([a-z_]+\.[a-z_]|\.yaml|\.csv|:[0-9]+|/|section|key)' "$work/stderr"; then
      echo "UNNAMED mutation $k (kind $kind, line $((i + 1)) of $name): $(head -c 300 "$work/stderr")"
      unnamed=$((unnamed + 1))
    fi
  else
    echo "CRASH mutation $k (kind $kind, line $((i + 1)) of $name): exit $rc: $(head -c 300 "$work/stderr")"
    sed 's/^/    /' "$f" | head -40
    crashes=$((crashes + 1))
  fi
  rm -f "$f"
done
echo "fuzz: $mutations mutations: $valid valid, $refused refused with one line naming the entry," \
     "$unnamed refused without, $crashes crashes, $hangs hangs"
[ "$crashes" -eq 0 ] && [ "$hangs" -eq 0 ] && [ "$unnamed" -eq 0 ]
