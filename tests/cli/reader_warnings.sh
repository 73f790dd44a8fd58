#!/usr/bin/env bash
# What the photometry readers warn about reaches the user of `compute`: the table prints each
# file's warnings once, and summary.json lists them per luminaire in luminaires.items.
# usage: bash reader_warnings.sh <luxgrid-binary> <source-dir> <work-dir>
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
source "$here/lib/photometry.sh"
luxgrid=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
work=$3
rm -rf "$work" && mkdir -p "$work/lum" && cd "$work"
fail() { echo "FAIL: $*"; exit 1; }

# Two negative candela values (the reader sets them to 0 and says so), and a clean file.
cat > lum/negative.ies <<'IES'
IESNA:LM-63-2002
[TEST] negative candela on purpose
TILT=NONE
1 1000 1 3 1 1 2 0 0 0
1 1 0
0 90 180
0
100 -5 -2
IES
write_isotropic_ies lum/iso.ies
cat > scene.json <<'JSON'
{"format": "luxgrid-scene/1", "name": "warn", "room": {"length": 4, "width": 3, "height": 2.8},
 "reflectance": {"ceiling": 0.7, "walls": 0.5, "workplane": 0.2}, "texel_size": 0.1,
 "luminaires": [
   {"photometry": "lum/negative.ies", "position": [1, 1.5, 2.5]},
   {"photometry": "lum/negative.ies", "position": [3, 1.5, 2.5]},
   {"photometry": "lum/iso.ies", "position": [2, 1.5, 2.5]}]}
JSON
"$luxgrid" compute scene.json -o out -q > stdout.txt 2> stderr.txt || fail "compute failed: $(cat stderr.txt)"
expected="  photometry warning: lum/negative.ies: 2 negative candela value(s) (down to -5) set to 0"
[ "$(grep -c 'photometry warning:' stdout.txt)" = 1 ] || fail "one warning line per file expected: $(cat stdout.txt)"
grep -qxF "$expected" stdout.txt || fail "warning line missing: $(cat stdout.txt)"
python3 - out/summary.json <<'PY'
import json, sys
items = json.load(open(sys.argv[1]))["luminaires"]["items"]
assert [i["photometry"] for i in items] == ["lum/negative.ies", "lum/negative.ies", "lum/iso.ies"], items
assert items[0]["warnings"] == ["2 negative candela value(s) (down to -5) set to 0"], items[0]
assert items[1]["warnings"] == items[0]["warnings"] and items[2]["warnings"] == [], items
assert all(i["point_source"] is True for i in items)
# The clean isotropic file: 79.577 cd x 4 pi = 1000.0 lm (to the 5 digits of the table).
assert abs(items[2]["luminaire_lumens"] - 79.577 * 4 * 3.141592653589793) < 1e-6 * 1000, items[2]
PY
echo "reader warnings ok"
