#!/usr/bin/env bash
# `luxgrid compute` end to end on the bundled example: exit status, the contract's files, CSV
# shapes, the summary's identities, --direct-only, and a failure that leaves nothing behind.
# Usage: compute_outputs.sh <luxgrid-binary> <source-dir> <work-dir>
set -euo pipefail
lg=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
"$lg" compute "$src/examples/office.json" -o "$work/out" --quiet > "$work/stdout.txt"
grep -q "workplane: Em =" "$work/stdout.txt"
for f in summary.json sensors.csv workplane.csv workplane.exr workplane.png; do test -s "$work/out/$f"; done
for face in floor ceiling wall_x0 wall_x1 wall_y0 wall_y1; do
  for ext in csv exr png; do test -s "$work/out/$face.$ext"; done
done
"$lg" compute "$src/examples/office.json" -o "$work/direct" --direct-only --quiet > /dev/null
python3 - "$work" <<'PY'
import csv, json, sys, os
work = sys.argv[1]
s = json.load(open(os.path.join(work, "out", "summary.json")))
assert s["format"] == "luxgrid-results/1" and s["scene"] == "office-6x4" and s["indirect"] == "basic"
for key in ("surfaces", "workplane", "faces", "luminaires", "utilance", "timing_ms", "reflectance_used"):
    assert key in s, key
# The example's luminaires declare a 1.2 x 0.15 x 0.05 m box in metres (the IES header line
# "... 2 0.15 1.2 0.05": width along C90, length along C0, height) and its downlight a 0.2 m
# disk; both emit from their openings (no "point_source" in the scene), with no warning.
for item in s["luminaires"]["items"]:
    if item["photometry"].endswith("direct-indirect.ies"):
        assert item["opening_m"] == {"shape": "box", "length": 1.2, "width": 0.15, "height": 0.05}, item
    else:
        assert item["opening_m"] == {"shape": "disk", "length": 0.2, "width": 0.2, "height": 0.0}, item
    assert item["point_source"] is False, item
assert not any("luminous opening" in w for w in s["warnings"]), s["warnings"]
surf = s["surfaces"]
mf = 0.8  # examples/office.json
for name in ("ceiling", "frieze", "walls", "workplane"):
    v = surf[name]
    for k in ("area_m2", "direct_flux_lm", "total_flux_lm", "direct_lux", "indirect_lux", "mean_lux"):
        assert k in v, (name, k)
    if v["area_m2"] > 0:
        assert abs(v["direct_lux"] - v["direct_flux_lm"] / v["area_m2"]) < 1e-9 * max(1, v["direct_lux"])
        assert abs(v["mean_lux"] - v["total_flux_lm"] / v["area_m2"]) < 1e-9 * max(1, v["mean_lux"])
        assert abs(v["indirect_lux"] - (v["mean_lux"] - v["direct_lux"])) < 1e-9 * max(1, v["mean_lux"])
# Areas of the 6 x 4 x 3 room with planes at 0.85 and 2.6 m.
assert abs(surf["ceiling"]["area_m2"] - 24) < 1e-9 and abs(surf["frieze"]["area_m2"] - 20 * 0.4) < 1e-9
assert abs(surf["walls"]["area_m2"] - 20 * 1.75) < 1e-9 and abs(surf["workplane"]["area_m2"] - 24) < 1e-9
# Contract identity: F over the four surfaces = luminaire lumens (maintained), to the grid accuracy.
F = sum(surf[n]["direct_flux_lm"] for n in surf)
lm = s["luminaires"]["luminaire_lumens"]
assert abs(F - mf * lm) < 2e-3 * lm, (F, lm)
# Contract identity: the direct flux over the six room faces (not the working plane, which is a
# measuring plane inside the room) = luminaire lumens (maintained), to the grid accuracy.
room_faces = ("floor", "ceiling", "wall_x0", "wall_x1", "wall_y0", "wall_y1")
assert set(room_faces) | {"workplane"} == set(s["faces"]), sorted(s["faces"])
six = sum(s["faces"][f]["direct_flux_lm"] for f in room_faces)
assert abs(six - mf * lm) < 2e-3 * lm, (six, mf * lm)
wp = s["workplane"]
assert wp["nu"] == 120 and wp["nv"] == 80
assert abs(wp["uniformity_u0"] - wp["min_lux"] / wp["mean_lux"]) < 1e-9
assert abs(wp["diversity_ud"] - wp["min_lux"] / wp["max_lux"]) < 1e-9
assert abs(s["utilance"] - surf["workplane"]["total_flux_lm"] / mf / lm) < 1e-9
# CSV shapes: header, nu*nv rows, v-major order.
shape = {"floor": (120, 80), "ceiling": (120, 80), "workplane": (120, 80), "wall_x0": (80, 60), "wall_x1": (80, 60),
         "wall_y0": (120, 60), "wall_y1": (120, 60)}
for face, (nu, nv) in shape.items():
    rows = list(csv.reader(open(os.path.join(work, "out", face + ".csv"))))
    assert rows[0] == ["x", "y", "z", "direct_lux", "indirect_lux", "lux"], rows[0]
    assert len(rows) == 1 + nu * nv, (face, len(rows))
    r1, r2 = [float(x) for x in rows[1]], [float(x) for x in rows[2]]
    if face in ("floor", "ceiling", "workplane", "wall_y0", "wall_y1"):
        assert abs(r2[0] - r1[0] - 0.05) < 1e-6  # u along +x first
    else:
        assert abs(r2[1] - r1[1] - 0.05) < 1e-6  # u along +y first
    # The face's direct flux is its direct texel sum times the cell area (0.05 m texels here).
    direct_sum = sum(float(r[3]) for r in rows[1:])
    assert abs(direct_sum * 0.05 * 0.05 - s["faces"][face]["direct_flux_lm"]) <= 1e-5 * max(1.0, direct_sum * 0.0025), face
    for r in rows[1:50]:
        d, i, t = float(r[3]), float(r[4]), float(r[5])
        assert abs(d + i - t) <= 1e-4 * max(1.0, t)
sens = list(csv.reader(open(os.path.join(work, "out", "sensors.csv"))))
assert sens[0] == ["name", "x", "y", "z", "nx", "ny", "nz", "direct_lux", "indirect_lux", "lux"]
assert [r[0] for r in sens[1:]] == ["desk", "whiteboard"]
d = json.load(open(os.path.join(work, "direct", "summary.json")))
assert d["indirect"] == "none"
for n, v in d["surfaces"].items():
    assert v["indirect_lux"] == 0 and v["total_flux_lm"] == v["direct_flux_lm"], n
print("compute outputs ok")
PY
# An output folder that cannot be created: exit 1, one error line.
touch "$work/not-a-dir"
set +e
"$lg" compute "$src/examples/office.json" -o "$work/not-a-dir/out" --quiet 2> "$work/err.txt" > /dev/null
rc=$?
set -e
test "$rc" -eq 1 || { echo "expected exit 1, got $rc"; cat "$work/err.txt"; exit 1; }
grep -q "^luxgrid: error: " "$work/err.txt"
echo ok
