#!/usr/bin/env bash
# `luxgrid sweep`: the cartesian product in nested-loop order, each variant equal to
# `luxgrid compute` of the same scene, a bad variant reported on its line while the sweep goes
# on, --jobs 2 equal to --jobs 1, and a bad sweep refused with exit 2 and one line.
# usage: bash sweep.sh <luxgrid-binary> <source-dir> <work-dir>
set -euo pipefail
lg=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
src=$(cd "$2" && pwd) work=$3
rm -rf "$work" && mkdir -p "$work" && cd "$work"
fail() { echo "FAIL: $*"; exit 1; }
cp -r "$src/examples/luminaires" . && cp "$src/examples/office.json" .

"$lg" sweep office.json --set /luminaires/0/position/0=1.0,2.0,-5 --set /reflectance/walls=0.3,0.5 -o one.jsonl -q \
  || fail "sweep exit $?"
[ ! -e one.jsonl.tmp-* ] 2>/dev/null || fail "a temporary file was left"
"$lg" sweep office.json --set /luminaires/0/position/0=1.0,2.0,-5 --set /reflectance/walls=0.3,0.5 -o two.jsonl -q --jobs 2 \
  || fail "sweep --jobs 2 exit $?"

# Each good variant against `compute` of the same scene, written by hand from the "set".
python3 - "$lg" <<'PY'
import json, subprocess, sys, copy
lg = sys.argv[1]
base = json.load(open("office.json"))
lines = [json.loads(l) for l in open("one.jsonl")]
assert [l["variant"] for l in lines] == list(range(6)), lines
# First --set slowest: x = 1, 1, 2, 2, -5, -5 and walls = 0.3, 0.5, 0.3, ...
assert [l["set"]["/luminaires/0/position/0"] for l in lines] == [1.0, 1.0, 2.0, 2.0, -5, -5]
assert [l["set"]["/reflectance/walls"] for l in lines] == [0.3, 0.5] * 3
for l in lines[4:]:
    assert "summary" not in l and "/luminaires/0/position: outside the room" in l["error"], l
def strip(s):
    s = copy.deepcopy(s); s.pop("timing_ms"); return s
for l in lines[:4]:
    scene = copy.deepcopy(base)
    scene["luminaires"][0]["position"][0] = l["set"]["/luminaires/0/position/0"]
    scene["reflectance"]["walls"] = l["set"]["/reflectance/walls"]
    json.dump(scene, open("variant.json", "w"))
    subprocess.run([lg, "compute", "variant.json", "-o", "vout", "-q"], check=True, stdout=subprocess.DEVNULL)
    want = strip(json.load(open("vout/summary.json"))); got = strip(l["summary"])
    want.pop("scene"); got.pop("scene")
    assert got == want, (l["variant"], [k for k in want if want[k] != got.get(k)])
two = [json.loads(l) for l in open("two.jsonl")]
assert [strip(l["summary"]) if "summary" in l else l for l in two] == \
       [strip(l["summary"]) if "summary" in l else l for l in lines], "--jobs 2 differs from --jobs 1"
print("sweep: 4 variants equal compute, 2 bad variants reported, --jobs 2 equal")
PY

# A bad sweep: exit 2, one line, no output file.
for args in "--set /nope/x=1,2" "--set /texel_size=" "--set texel_size=1" "--set /texel_size=[1"; do
  set +e
  "$lg" sweep office.json $args -o bad.jsonl > out.txt 2> err.txt
  rc=$?
  set -e
  [ "$rc" = 2 ] || fail "$args: exit $rc, expected 2"
  [ "$(wc -l < err.txt)" = 1 ] && grep -q "^luxgrid: error: --set " err.txt || fail "$args: $(cat err.txt)"
  [ ! -e bad.jsonl ] || fail "$args: an output file was written"
done
echo "sweep ok"
