#!/usr/bin/env bash
# `luxgrid photometry`: the contract's JSON keys on the bundled files, and file:line errors
# with exit 2 on malformed input (real corpus files when LUXGRID_REAL_PHOTOMETRY_DIR exists).
set -euo pipefail
lg=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
"$lg" photometry "$src/examples/luminaires/direct-indirect.ies" --json > "$work/p.json"
"$lg" photometry "$src/examples/luminaires/direct-indirect.ies" > "$work/p.txt"
python3 - "$work/p.json" <<'PY'
import json, sys
p = json.load(open(sys.argv[1]))
keys = ["file", "format", "photometric_type", "n_c", "n_gamma", "symmetry", "c_range_deg", "gamma_range_deg", "lamps",
        "lumens_per_lamp", "rated_lumens", "luminaire_lumens", "lor", "dlor", "ulor", "max_cd", "multiplier", "tilt",
        "luminous_opening_m", "warnings"]
for k in keys:
    assert k in p, k
assert p["format"] == "IES LM-63-2002" and p["photometric_type"] == "C" and p["symmetry"] == "quadrant"
assert p["n_c"] == 5 and p["n_gamma"] == 37 and p["rated_lumens"] == 4000
assert abs(p["lor"] - p["luminaire_lumens"] / 4000) < 1e-9
assert abs(p["dlor"] + p["ulor"] - p["lor"]) < 1e-9
assert p["luminous_opening_m"] == {"width": 0.15, "length": 1.2, "height": 0.05}
PY
# A file we write: truncated candela data -> exit 2, "file:line:".
printf 'IESNA:LM-63-2002\nTILT=NONE\n1 1000 1 3 1 1 2 0 0 0\n1 1 10\n0 45 90\n0\n100 90\n' > "$work/truncated.ies"
set +e
"$lg" photometry "$work/truncated.ies" --json > /dev/null 2> "$work/err.txt"
rc=$?
set -e
test "$rc" -eq 2 || { echo "expected exit 2, got $rc"; cat "$work/err.txt"; exit 1; }
grep -qE "^luxgrid: error: .*truncated.ies:[0-9]+: " "$work/err.txt" || { cat "$work/err.txt"; exit 1; }
test "$(wc -l < "$work/err.txt")" -eq 1
real=${LUXGRID_REAL_PHOTOMETRY_DIR:-}
if [ -n "$real" ] && [ -d "$real" ]; then
  for f in MDL-SDK__test_file_format_error.ies IESViewer360__test_rev-c00313a.ies ies_rescale__Truncated_Profile_-_01.IES; do
    set +e
    "$lg" photometry "$real/$f" --json > /dev/null 2> "$work/err.txt"
    rc=$?
    set -e
    test "$rc" -eq 2 || { echo "$f: expected exit 2, got $rc"; exit 1; }
    grep -qE "^luxgrid: error: .*:[0-9]+: " "$work/err.txt" || { echo "$f:"; cat "$work/err.txt"; exit 1; }
  done
  # Every real file: a clean exit 0 or 2, never a crash.
  for f in "$real"/*.ies "$real"/*.IES "$real"/*.ldt "$real"/*.LDT; do
    [ -e "$f" ] || continue
    set +e
    "$lg" photometry "$f" --json > /dev/null 2>&1
    rc=$?
    set -e
    [ "$rc" -eq 0 ] || [ "$rc" -eq 2 ] || { echo "$f: exit $rc"; exit 1; }
  done
else
  echo "real photometry corpus not found (LUXGRID_REAL_PHOTOMETRY_DIR); corpus part skipped"
fi
echo ok
