#!/usr/bin/env bash
# `luxgrid photometry FILE --ugr-table [--shr 0.25|1] [--json]` (contract, "Calculation areas,
# cylindrical illuminance and glare"; docs/glare.md): the data-sheet text with its 19 rooms,
# the contract's JSON with 19 x 5 arrays per view, and exit 2 with one error line for an SHR
# other than 0.25 or 1 and for a file without a luminous area.
# usage: bash ugr_table.sh <luxgrid-binary> <source-dir> <work-dir>
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
source "$here/lib/photometry.sh"
lg=$1 work=$3
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }

# A flat Lambertian panel, 0.6 x 0.6 m, one 4000 lm lamp: I = (4000 / pi) cos(gamma) below.
python3 - "$work/panel.ies" <<'PY'
import math, sys
gamma = list(range(0, 181, 5))
i0 = 4000 / math.pi
cd = [i0 * math.cos(math.radians(g)) if g < 90 else 0.0 for g in gamma]
with open(sys.argv[1], "w") as f:
    f.write("IESNA:LM-63-2002\n[TEST] Lambertian panel for the UGR table\nTILT=NONE\n")
    f.write("1 4000 1 %d 1 1 2 0.6 0.6 0\n1 1 0\n" % len(gamma))
    f.write(" ".join(str(g) for g in gamma) + "\n0\n")
    f.write(" ".join("%.4f" % v for v in cd) + "\n")
PY

"$lg" photometry "$work/panel.ies" --ugr-table > "$work/table.txt"
rows=$(grep -cE '^ *[0-9]+H +[0-9]+H( +[0-9.-]+){10}$' "$work/table.txt" || true)
[ "$rows" -eq 19 ] || { cat "$work/table.txt"; fail "expected 19 room rows, found $rows"; }
grep -q 'crosswise' "$work/table.txt" || fail "no crosswise header"
grep -q 'endwise' "$work/table.txt" || fail "no endwise header"
grep -qE '^correction( +\+4\.8){10}$' "$work/table.txt" || { cat "$work/table.txt"; fail "no correction row of +4.8 (8 log10 4)"; }
grep -q 'SHR 1.00' "$work/table.txt" || fail "the table does not say its SHR"

for shr in 1 0.25; do
  "$lg" photometry "$work/panel.ies" --ugr-table --shr "$shr" --json > "$work/table_$shr.json"
  python3 - "$work/table_$shr.json" "$shr" <<'PY'
import json, math, sys
t = json.load(open(sys.argv[1]))
keys = list(t)
assert keys[:6] == ["shr", "rooms", "reflectances", "crosswise", "endwise", "correction"], keys
assert t["shr"] == float(sys.argv[2]), t["shr"]
assert len(t["rooms"]) == 19 and t["rooms"][0] == [2, 2] and t["rooms"][18] == [12, 8], t["rooms"]
assert t["reflectances"][0] == [0.7, 0.5, 0.2] and len(t["reflectances"]) == 5
for view in ("crosswise", "endwise"):
    assert len(t[view]) == 19 and all(len(r) == 5 for r in t[view]), view
    # A bare Lambertian panel: every cell a plausible glare rating for 1000 lm.
    assert all(isinstance(v, float) and 5 < v < 30 for r in t[view] for v in r), t[view]
assert abs(t["correction"] - 8 * math.log10(4)) < 1e-9, t["correction"]
PY
done

# Exit 2 with one line "luxgrid: error: ..." for bad usage and for a file with no area.
expect_error() {
  local what=$1
  shift
  set +e
  "$lg" "$@" > /dev/null 2> "$work/err.txt"
  local rc=$?
  set -e
  [ "$rc" -eq 2 ] || { cat "$work/err.txt"; fail "$what: expected exit 2, got $rc"; }
  [ "$(wc -l < "$work/err.txt")" -eq 1 ] || { cat "$work/err.txt"; fail "$what: expected one error line"; }
  grep -q '^luxgrid: error: ' "$work/err.txt" || { cat "$work/err.txt"; fail "$what: no 'luxgrid: error:'"; }
}
expect_error "--shr 0.5" photometry "$work/panel.ies" --ugr-table --shr 0.5
expect_error "--shr abc" photometry "$work/panel.ies" --ugr-table --shr abc --json
expect_error "--shr without --ugr-table" photometry "$work/panel.ies" --shr 1
write_isotropic_ies "$work/point.ies"
expect_error "point source" photometry "$work/point.ies" --ugr-table
grep -q 'luminous area' "$work/err.txt" || { cat "$work/err.txt"; fail "the error does not name the missing luminous area"; }
echo ok
