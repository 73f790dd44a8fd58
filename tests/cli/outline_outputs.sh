#!/usr/bin/env bash
# A room of any shape with obstacles end to end (contract: "Rooms of any shape, and
# obstacles"): `luxgrid compute --direct-only` on the bundled L-shaped office writes every face
# (room and obstacles) with its CSV, EXR and PNG; summary.json lists faces and obstacles; the
# direct flux over every face equals the luminaires' lumens; CSV rows are the present cells;
# and the radiosity mode (the default for such rooms) runs.
# Usage: outline_outputs.sh <luxgrid-binary> <source-dir> <work-dir>
set -euo pipefail
lg=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
"$lg" compute "$src/examples/l-office.json" -o "$work/out" --direct-only --quiet > "$work/stdout.txt"
grep -q "obstacle desk-1           top: mean" "$work/stdout.txt"
for face in floor ceiling wall_0 wall_1 wall_2 wall_3 wall_4 wall_5 workplane desk-1.top desk-1.side_0 cabinet.top; do
  for ext in csv exr png; do test -s "$work/out/$face.$ext"; done
done
test ! -e "$work/out/desk-1.bottom.csv"   # on the floor
test ! -e "$work/out/cabinet.side_2.csv"  # against wall_2 (y = 4)
python3 - "$work" <<'PY'
import csv, json, sys, os, math
work = sys.argv[1]
s = json.load(open(os.path.join(work, "out", "summary.json")))
faces = s["faces"]
assert s["indirect"] == "none"
assert set(s["obstacles"]) == {"desk-1", "desk-2", "desk-3", "desk-4", "cabinet"}, s["obstacles"]
assert s["obstacles"]["cabinet"] == ["cabinet.top", "cabinet.side_0", "cabinet.side_1", "cabinet.side_3"]
for name in s["obstacles"]["desk-1"]:
    assert name in faces, name
# The L: 8 x 4 plus 4 x 3 = 44 m2 of floor on a 80 x 70 bounding grid at 0.1 m; the working plane
# at 0.75 m loses the cabinet's 1.2 x 0.6 m cross-section (the desks' tops are level with it).
assert faces["floor"]["nu"] == 80 and faces["floor"]["nv"] == 70 and faces["floor"]["cells"] == 4400
assert abs(faces["floor"]["area_m2"] - 44) < 1e-9 and abs(faces["workplane"]["area_m2"] - 43.28) < 1e-9
# Every lumen lands on one face, room or obstacle (the working plane is a measuring plane).
mf = s["maintenance_factor"]
lm = s["luminaires"]["luminaire_lumens"]
total = sum(v["direct_flux_lm"] for k, v in faces.items() if k != "workplane")
assert abs(total / (mf * lm) - 1) < 1e-3, (total, mf * lm)
# CSV rows: the present cells only.
with open(os.path.join(work, "out", "workplane.csv")) as f:
    rows = list(csv.reader(f))
assert rows[0] == ["x", "y", "z", "direct_lux", "indirect_lux", "lux"]
assert len(rows) - 1 == faces["workplane"]["cells"], (len(rows) - 1, faces["workplane"]["cells"])
for r in rows[1:]:
    x, y = float(r[0]), float(r[1])
    assert not (x > 4 and y > 4), r                     # nothing from the notch
    assert not (5.9 < x < 7.1 and 3.4 < y < 4.0), r     # nor from inside the cabinet
PY
# The radiosity mode, the default for such a room: the solver's report, and the indirect light
# in the texels (every face brighter than its direct light on average).
"$lg" compute "$src/examples/l-office.json" -o "$work/radiosity" --quiet > "$work/radiosity.txt"
grep -q "solver: radiosity-pcg, [0-9]* patches" "$work/radiosity.txt"
python3 - "$work" <<'PY'
import json, sys, os
s = json.load(open(os.path.join(sys.argv[1], "radiosity", "summary.json")))
assert s["indirect"] == "radiosity" and s["solver"]["method"] == "radiosity-pcg" and s["solver"]["converged"], s["solver"]
assert s["radiosity"]["patches"] > 1000, s["radiosity"]
for name in ("ceiling", "walls", "workplane"):
    v = s["surfaces"][name]
    assert v["indirect_lux"] > 0 and abs(v["mean_lux"] - v["direct_lux"] - v["indirect_lux"]) < 1e-6 * v["mean_lux"], (name, v)
# The task area on desk-1's top (rect [0.7, 1.1, 2.3, 1.9] at 0.75 m, the desk's height): its
# 5 x 3 points lie on the box's top face and see the luminaires above it, with the same lookup,
# visibility and gather as the sensor "desk-1 centre" at the same point (1.5, 1.5, 0.75).
import csv
rows = list(csv.DictReader(open(os.path.join(sys.argv[1], "radiosity", "area_desk-1.csv"))))
assert len(rows) == 15 and all(float(r["z"]) == 0.75 for r in rows), len(rows)
centre = [r for r in rows if abs(float(r["x"]) - 1.5) < 1e-9 and abs(float(r["y"]) - 1.5) < 1e-9]
sensor = [x for x in s["sensors"] if x["name"] == "desk-1 centre"][0]
assert len(centre) == 1 and abs(float(centre[0]["E_lux"]) - sensor["lux"]) < 1e-4 * sensor["lux"], (centre, sensor)
assert s["areas"]["desk-1"]["Emin"] > 0.3 * s["areas"]["desk-1"]["Em"], s["areas"]["desk-1"]  # lit, not inside the box
# The wing desk's seat sees the main wing's luminaires only past the L's corner: the others are hidden.
seat = s["observers"]["wing desk seat"]
assert any("hidden" in w for w in seat["warnings"]), seat
PY
echo "outline outputs: ok"
