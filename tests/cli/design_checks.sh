#!/usr/bin/env bash
# EN 12464-1 design checks from the CLI (contract: "Calculation areas, cylindrical illuminance
# and glare"): area_<name>.csv, summary.json's areas, observers and compliance, the printed
# compliance table, and --check's exit status 3 on a failing item (0 when every item passes).
# Usage: design_checks.sh <luxgrid-binary> <source-dir> <work-dir>
set -euo pipefail
lg=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work" && cd "$work"
# A 0.6 x 0.6 m downlight panel, 4000 lm, about Lambertian (I = 1273 cos gamma cd).
mkdir -p lum
cat > lum/panel.ies <<'IES'
IESNA:LM-63-2002
[TEST] square panel
TILT=NONE
1 4000 1 5 1 1 2 0.6 0.6 0
1 1 0
0 30 60 90 180
0
1273 1102 636 0 0
IES

scene() {  # scene FILE EM_REQUIRED
  cat > "$1" <<JSON
{
  "format": "luxgrid-scene/1",
  "room": {"length": 6.0, "width": 4.0, "height": 3.0},
  "reflectance": {"ceiling": 0.7, "walls": 0.5, "workplane": 0.2},
  "texel_size": 0.1,
  "luminaires": [{"photometry": "lum/panel.ies", "position": [2.0, 2.0, 2.9]},
                 {"photometry": "lum/panel.ies", "position": [4.0, 2.0, 2.9]}],
  "areas": [
    {"name": "desk", "kind": "task", "rect": [1.2, 1.6, 2.8, 2.4], "height": 0.75,
     "requirements": {"Em": $2, "U0": 0.4, "UGR_L": 28}},
    {"name": "room", "rect": [0, 0, 6, 4], "height": 0.85, "border": 0.5}
  ],
  "observers": [{"name": "seat", "position": [1.0, 2.0, 1.2], "view_azimuth_deg": "all"}],
  "walls_ceiling_check": true
}
JSON
}

scene pass.json 1
"$lg" compute pass.json -o out --quiet --check > pass.txt
grep -q "compliance (EN 12464-1):" pass.txt
grep -Eq "desk.Em +>= 1 +[0-9.]+ +PASS" pass.txt
grep -q "compliance: every item passes" pass.txt

scene fail.json 100000
set +e
"$lg" compute fail.json -o out_fail --quiet --check > fail.txt 2> fail.err
rc=$?
set -e
[ "$rc" -eq 3 ] || { echo "--check on a failing item exited $rc, expected 3"; exit 1; }
grep -Eq "desk.Em +>= 1e\+05 +[0-9.]+ +FAIL" fail.txt
grep -q "compliance check failed" fail.err
test -s out_fail/summary.json  # the results are written whatever the verdict
# Without --check the verdict does not change the exit status.
"$lg" compute fail.json -o out_fail2 --quiet > /dev/null

python3 - <<'PY'
import csv, json, math
s = json.load(open("out/summary.json"))
a = s["areas"]["desk"]
# 1.6 x 0.8 m: p = 0.2 * 5^log10(1.6) = 0.2778 m, 5.76 -> 5 and 2.88 -> 3 cells.
assert (a["nx"], a["ny"], a["points"]) == (5, 3, 15), a
assert abs(a["spacing_m"] - 0.2777818) < 1e-6, a
for k in ("Em", "Emin", "Emax", "U0", "Ez", "Ez_min", "U0z", "modelling", "surrounding"):
    assert k in a, k
assert abs(a["U0"] - a["Emin"] / a["Em"]) < 1e-12
sur = a["surrounding"]
assert sur["required_Em"] == 1 and sur["required_U0"] == 0.4, sur
rows = list(csv.reader(open("out/area_desk.csv")))
assert rows[0] == ["x", "y", "z", "E_lux", "Ez_lux"], rows[0]
assert len(rows) == 16 and all(float(r[2]) == 0.75 for r in rows[1:])
em = sum(float(r[3]) for r in rows[1:]) / 15
assert abs(em - a["Em"]) < 1e-6 * em, (em, a["Em"])
ez = sum(float(r[4]) for r in rows[1:]) / 15
assert abs(ez - a["Ez"]) < 1e-6 * ez, (ez, a["Ez"])
assert len(list(csv.reader(open("out/surrounding_desk.csv")))) == sur["points"] + 1
o = s["observers"]["seat"]
assert len(o["azimuths"]) == 24 and o["UGR"] == max(x["UGR"] for x in o["azimuths"] if x["UGR"] is not None), o
# UGR from its own terms and background (ugr.md 1).
total = sum(t["term"] for t in o["terms"])
assert abs(o["UGR"] - 8 * math.log10(0.25 / o["Lb"] * total)) < 1e-9
items = [c["item"] for c in s["compliance"]]
assert items == ["desk.Em", "desk.U0", "desk.UGR_L", "desk.surrounding.Em", "desk.surrounding.U0",
                 "walls.Em", "walls.U0", "ceiling.Em", "ceiling.U0"], items
assert all(c["pass"] for c in s["compliance"]), s["compliance"]
f = json.load(open("out_fail/summary.json"))
bad = [c for c in f["compliance"] if not c["pass"]]
assert [c["item"] for c in bad] == ["desk.Em", "desk.surrounding.Em"], bad  # 500 lx asked of the band
# The surrounding requirement follows the task's Em (>= 750 -> 500).
assert f["areas"]["desk"]["surrounding"]["required_Em"] == 500
PY
echo "design checks: ok"
